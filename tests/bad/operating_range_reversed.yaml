# expect: 4:36: operating: speed_min = 400 rad/s must be <= speed_max = 350 rad/s
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
operating: {speed: 300, speed_min: 400, speed_max: 350}
