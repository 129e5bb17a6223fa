"""HOG person-window helpers shared by the SVM trainer and its tests.

Mirrors src/core/hog_classifier.cpp (window layout, crop, HOG parameters): a model trained
on these crops is only valid if the C++ side extracts windows the same way.
"""
