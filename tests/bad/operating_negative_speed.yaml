# expect: 4:20: operating: speed = -314.159
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
operating: {speed: -3000rpm}
