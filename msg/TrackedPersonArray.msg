# All current tracks. header.stamp is the time the tracker state refers to;
# header.frame_id is the frame of every TrackedPerson position and velocity.
Header header
pdt/TrackedPerson[] tracks
