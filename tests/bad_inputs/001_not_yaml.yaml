name: [unclosed
uav: {start: [0, 0, 2]
  : : ]]
