# pybullet_data's mug, standing on the table, picked from above and put on a 10 cm high shelf:
# the goal, the mug within 5 cm of the shelf's centre, resting on it, upright.
statemachine:
  name: shelf_mug
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: mug, shape: mesh, mesh: objects/mug.urdf, mass: 0.1, position: [0.2, 0.6, 0.003],
         approach: [0, 0, -1]}
    obstacles:
      - {name: shelf, shape: box, size: [0.16, 0.16, 0.10], position: [0.0, 0.5, 0.05]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: mug, distance: 0.15}
    - {name: preshape, type: move, movement: guarded, hand_shape: cylindrical_preshape, object: mug, velocity: 0.1}
    - {name: grasp, type: grasp, hand_shape: cylindrical, object: mug}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.2, 0.6, 0.30]}], velocity: 0.15}
    - {name: carry, type: transport, movement: constrained, fixed_axes: [x, y], path: [{position: [0.0, 0.5, 0.30]}], velocity: 0.2}
    - {name: put_down, type: place, movement: guarded, velocity: 0.05, force_threshold: 4}
    - {name: let_go, type: release, hand_shape: open, distance: 0.08}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: preshape, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: preshape, destination: grasp, events: [success]}
    - {origin: preshape, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: lift, destination: carry, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: carry, destination: put_down, events: [success, grasp_stable]}
    - {origin: carry, destination: fail_end, events: [grasp_lost]}
    - {origin: carry, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: put_down, destination: let_go, events: [success]}
    - {origin: put_down, destination: fail_end, events: [failure]}
    - {origin: put_down, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: let_go, destination: success_end, events: [success]}
    - {origin: let_go, destination: fail_end, events: [{timeout: {duration: 10}}]}
