# expect: 4:20: 'speed' in operating: unknown speed unit in '3000 rps'
whirl: 1
nodes: [{id: 1, z: 0.0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}]
operating: {speed: 3000 rps}
