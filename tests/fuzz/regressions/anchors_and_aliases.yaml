a: &x [1, 2, 3]
ball:
  color: *x
  launch: {position: *x}
