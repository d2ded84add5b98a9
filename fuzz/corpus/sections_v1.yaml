# every section of format 1 added with journal bearings (a fuzz seed; must read cleanly)
whirl: 1
gravity: [0, -9.81, 0]
materials: [{name: steel, E: 2.1e11, nu: 0.3, rho: 7800}]
nodes: [{id: 1, z: 0}, {id: 2, z: 0.2}, {id: 3, z: 0.4}, {id: 4, z: 0.6}]
rods: [{nodes: [1, 2], od: 0.02, material: steel}]
masses: [{node: 3, m: 2.0, Jt: 0.01, Jp: 0.02}]
journal_bearings:
  - {node: 1, model: finite, diameter: 0.02, length: 0.01, clearance: 2e-5, viscosity: 0.02,
     cavitation: reynolds, eps_max: 0.9, n_theta: 32, n_axial: 4, tol: 1e-3, feed_at_max_film: true}
  - {node: 2, to: 4, model: short, diameter: 0.02, length: 0.005, clearance: 2e-5, viscosity: 0.02}
rigid_links:
  - {master: 3, slaves: [4]}
magnetic_controls:
  - {node: 2, kp: 1e5, kd: 100, x0: 0, y0: 1e-5, eta: 0.8, kz: 2e5, beta: 1, sigma: 0.5, n: 1}
harmonic_loads:
  - {node: 2, fx: 1, fy: 2, fz: 0, mx: 0, my: 0, mz: 0, freq: 60, phase: 0.1}
base_motion: {x: 0, y: 1e-4, z: 0, tx: 0, ty: 0, tz: 0, phase_x: 0, phase_y: 0.5, phase_z: 0,
              phase_tx: 0, phase_ty: 0, phase_tz: 0, freq: 30}
operating: {speed: 3000rpm, speed_min: 100, speed_max: 400}
