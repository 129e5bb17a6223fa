"""Synthetic ISR-like RGB-D + odometry ROS 1 bag generator (pdt project)."""
