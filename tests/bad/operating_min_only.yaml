# expect: 4:24: 'speed_min' in operating needs 'speed_max'
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
operating: {speed_min: 100}
