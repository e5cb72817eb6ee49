seed: 1e400
duration_s: -1e308
ball:
  radius_m: 0x10
