# Ground-truth annotations of the real validation frames (scripts/pdt_real/README.md).
#
# HAND-ANNOTATED: every `bbox` below was drawn by hand (2025, issue 8) by rendering the RGB
# image to PNG with a 50 px grid and reading the person's extent off it; expect +-5 px.
# bbox = [x, y, width, height] in pixels of the 640x480 RGB image (top-left origin).
# The 3D centroid is NOT annotated: the importer derives it from the depth inside the box
# (median back-projected point of the person's depth cluster, pdt_real/gtbuild.py).
# visible_fraction: a reasoned estimate (reason in `why`), not measured.
# UC3M frames with a NiTE user mask need no box: the mask gives box, pixels and centroid.

five_people:  # PCL test data five_people.pcd; people walking away from the camera
  # seed: body centres (optical frame, m) used by test/gtest/test_person_detector.cpp; the
  # centroid is the median of the box's points within `seed_radius` of the seed.
  seed_radius: 0.45
  persons:
    - {id: 1, bbox: [15, 62, 140, 418], seed: [-0.92, 0.20, 2.17], visible_fraction: 0.95,
       why: "green shirt, left; whole body, shoe at the bottom border"}
    - {id: 2, bbox: [145, 98, 100, 382], seed: [-0.60, 0.22, 2.42], visible_fraction: 0.9,
       why: "blue top; left edge behind person 1's arm, feet cut by the bottom border"}
    - {id: 3, bbox: [278, 103, 97, 337], seed: [0.12, 0.16, 2.88], visible_fraction: 1.0,
       why: "white shirt, farthest; whole body"}
    - {id: 4, bbox: [360, 105, 110, 345], seed: [0.47, 0.20, 2.64], visible_fraction: 0.95,
       why: "grey shirt; left arm partly behind person 3"}
    - {id: 5, bbox: [458, 50, 147, 430], seed: [0.76, 0.23, 1.93], visible_fraction: 0.9,
       why: "dark shirt, nearest; feet cut by the bottom border"}

tue_hsr:  # TU/e HSR bags; GT = the standing person in front (one per bag)
  # Boxes read off the RGB, then cross-checked against the person's depth silhouette
  # (agree within ~15 px; the depth has no floor/feet, so its box ends ~20 px higher).
  # People sitting at the left border and far in the background are not annotated (they
  # are not part of this GT); a detection on them scores as a false positive.
  2019-05-03-12-41-38: {bbox: [237, 58, 141, 422], visible_fraction: 0.95,
                        why: "standing, profile; ankles cut by the bottom border"}
  2019-05-03-12-42-18: {bbox: [273, 25, 202, 455], visible_fraction: 0.95,
                        why: "standing, hands on hips; feet cut by the bottom border"}
  2019-05-03-12-42-25: {bbox: [273, 25, 200, 455], visible_fraction: 0.95,
                        why: "standing, hands on hips; feet cut by the bottom border"}
  2019-05-03-12-42-30: {bbox: [229, 33, 211, 447], visible_fraction: 0.95,
                        why: "standing, right arm stretched out; feet cut by the border"}
  2019-05-03-12-42-34: {bbox: [233, 33, 204, 447], visible_fraction: 0.95,
                        why: "standing, right arm stretched out; feet cut by the border"}

uc3m_lab:
  # inside1's NiTE mask is empty, but the frame shows a person close to the camera (head
  # and shoulders, sitting in a chair, bottom right): annotated by hand.
  inside1:
    persons:
      - {id: 1, bbox: [225, 210, 365, 270], visible_fraction: 0.25, posture: 2,
         why: "head and shoulders only, ~0.6 m away, body below the bottom border"}
  # empty_lab: no person (a robot and a chair; kept as a no-person frame).
