# A cheap scene for batch-machinery tests (determinism, resume, sharding): a small eye, one sample.
name: small-batch
seed: 7
duration_s: 1.6
ball:
  launch:
    position: [5.0, 0.2, 1.4]
    target: [0.3, -0.18, 1.15]
    flight_time_s: 1.2
eye:
  image_size: [128, 128]   # smaller and a peripheral ball is under min_blob_px of coverage
  samples_per_pixel: 1
vary:
  flight_time_s: [1.05, 1.35]
  target_offset_m: [0.05, 0.08, 0.08]
  launch_offset_m: [0.3, 0.5, 0.1]
