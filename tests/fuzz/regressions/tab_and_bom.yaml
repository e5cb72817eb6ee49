name: x
	seed: 2
