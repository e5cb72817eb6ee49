# The default trial: an underhand toss from about 5 m, 1.2 s of flight, arriving in reach of the right
# hand at chest height. Every key not written here has the default that `eyecatch keys` lists.
name: underhand-toss
seed: 1
duration_s: 2.5
ball:
  radius_m: 0.035
  color: [1.0, 0.45, 0.05]      # linear RGB 0..1
  launch:
    position: [5.0, 0.2, 1.4]
    target: [0.3, -0.18, 1.15]  # passes here ...
    flight_time_s: 1.2          # ... this long after release
character:
  position: [0, 0, 0]           # feet, on the ground
  yaw_deg: 0                    # 0 = facing +x
  hand: right
eye:
  camera: foveated              # foveated | pinhole | fisheye (equidistant)
  image_size: [256, 256]
  fov_deg: 90
  samples_per_pixel: 4
perception:
  noise_model: neural           # a person's eyes (the report's Eq. 1); image: what the image shows
  acuity_arcmin: 1.0            # foveal resolution of either (20/20 = 1 arcmin)
  latency_s: 0.1                # visual delay from a frame to its use (people: about 100 ms)
  occlusions: []                # list of [from_s, to_s]: the ball is not visible then
motor:
  saccades: true                # false: no saccades
  pursuit: true                 # false: no smooth pursuit (with saccades false too: gaze stays put)
  head: true                    # false: head fixed on the torso
