"""Runtime-generated message classes: the ISR GT type has the real type name and md5."""

import genmsg
import genmsg.msg_loader as loader
from pdt_synth import msgs

# read_dsr_dataset/msg/MBOTpersonGTData.msg as published (github aamirahmad/read_dsr_dataset)
UPSTREAM = """Header header
string LeftFilename
string RightFilename
bool foundperson
bool foundMBOT
geometry_msgs/PoseWithCovariance poseMBOT
geometry_msgs/PoseWithCovariance posePerson
uint32 rightcamactive
uint32 leftcamactive
"""
SEARCH = {"std_msgs": ["/usr/share/std_msgs/msg"],
          "geometry_msgs": ["/usr/share/geometry_msgs/msg"], "pdt": [str(msgs.MSG_DIR)]}


def _md5_from_files(type_name, text=None):
    ctx = genmsg.MsgContext.create_default()
    if text is None:
        spec = loader.load_msg_by_type(ctx, type_name, SEARCH)
    else:
        spec = loader.load_msg_from_string(ctx, text, type_name)
    loader.load_depends(ctx, spec, SEARCH)
    return genmsg.compute_md5(ctx, spec)


def test_isr_type_name_and_md5_equal_the_real_ones():
    cls = msgs.isr_gt_class()
    assert cls._type == "read_dsr_dataset/MBOTpersonGTData"
    upstream = _md5_from_files("read_dsr_dataset/MBOTpersonGTData", UPSTREAM)
    assert cls._md5sum == upstream
    assert cls._md5sum == _md5_from_files("pdt/MBOTpersonGTData")  # what catkin would build


def test_pdt_types_match_the_msg_files():
    gt, arr = msgs.person_gt_classes()
    assert (gt._type, arr._type) == ("pdt/PersonGroundTruth", "pdt/PersonGroundTruthArray")
    assert gt._md5sum == _md5_from_files("pdt/PersonGroundTruth")
    assert arr._md5sum == _md5_from_files("pdt/PersonGroundTruthArray")
    assert "MSG: pdt/PersonGroundTruth" in arr._full_text
