# Kinect v1 depth-model constants fitted on REAL frames by
#   scripts/calibrate_sensor_model.py --keep-noise
# on 2026-12-15, from ../shared/data/real: PCL Kinect clouds five_people, no_people_desk, office_no_people
# and UC3M lab frames alberto1, alberto2, alvaro1, alvaro2, david_arnaud1, david_arnaud2, david_arnaud3, empty_lab, inside1, juggling1, juggling2, juggling3.
# Sensor only (noise, quantisation, grain, dropout, border); no detector constant.
# Read by scripts/pdt_synth/kinect.py (KinectParams defaults are overridden).
# Do not edit by hand: rerun the command above.
params:
  sigma_a: 0.0018
  sigma_b: 0
  disparity_scale: 341.85
  fine_sigma: 0.8
  coarse_sigma_x: 2.5
  coarse_sigma_y: 2.5
  coarse_weight: 0.7
  signal_s0: 0.00896
  signal_k: 3
  patch_sigma: 12
  border_left: 24
  border_right: 34
  border_top: 23
  border_bottom: 15
measured:  # the real-frame statistics the fit aimed at
  planar_noise_pcd_mm:  # band: [median residual std, patches]
    1-2m: [3.17, 600]
    2-3m: [10.92, 481]
    3-4m: [17.58, 215]
    4-5m: [33.44, 140]
  autocorr: {lag1_h: 0.559, lag1_v: 0.567, lag3_h: 0.169, lag3_v: 0.191}
  invalid_fraction_median: 0.222
  interior_invalid_median: 0.170
  invalid_in_big_blobs_median: 0.937
  quant_step_mm: {1.5: 6.0, 2.5: 16.0, 3.5: 32.0, 4.5: 55.0}
