# MPC512: a grasped box let go where nothing supports it. 'up' lifts it 15 cm and 'drop'
# releases it there (no place before it: it falls); 'shake' opens the hand in a move on the box
# a grasp holds 20 cm up; 'spread' opens it after a place (warned: a move lets go while the arm
# moves on). Not warned about: the release after the place, the open move after grasp_lost.
statemachine:
  name: hold_ends
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, position: [0.2, 0.6, 0.025]}
  states:
    - {name: over, type: move, movement: free, hand_shape: open, object: box, distance: 0.1}
    - {name: grasp, type: grasp, object: box}
    - {name: up, type: transport, movement: guarded, path: [{position: [0.2, 0.6, 0.2]}]}
    - {name: drop, type: release}
    - {name: over_again, type: move, movement: free, hand_shape: open, object: box, distance: 0.1}
    - {name: grasp_again, type: grasp, object: box}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.2, 0.6, 0.25]}]}
    - {name: shake, type: move, movement: guarded, hand_shape: open, path: [{position: [0.2, 0.6, 0.3]}]}
    - {name: over_last, type: move, movement: free, hand_shape: open, object: box, distance: 0.1}
    - {name: grasp_last, type: grasp, object: box}
    - {name: carry, type: transport, movement: guarded, path: [{position: [0.3, 0.6, 0.2]}]}
    - {name: place, type: place}
    - {name: let_go, type: release}
    - {name: over_placed, type: move, movement: free, hand_shape: open, object: box, distance: 0.1}
    - {name: grasp_placed, type: grasp, object: box}
    - {name: set_down, type: place}
    - {name: spread, type: move, movement: guarded, hand_shape: open, path: [{position: [0.3, 0.6, 0.2]}]}
    - {name: reopen, type: move, movement: free, hand_shape: open, object: box, distance: 0.1}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: over, destination: grasp, events: [success]}
    - {origin: grasp, destination: up, events: [success, grasp_stable]}
    - {origin: grasp, destination: reopen, events: [grasp_lost]}
    - {origin: up, destination: drop, events: [success]}
    - {origin: drop, destination: over_again, events: [success]}
    - {origin: over_again, destination: grasp_again, events: [success]}
    - {origin: grasp_again, destination: lift, events: [success, grasp_stable]}
    - {origin: lift, destination: shake, events: [success]}
    - {origin: shake, destination: over_last, events: [success]}
    - {origin: over_last, destination: grasp_last, events: [success]}
    - {origin: grasp_last, destination: carry, events: [success, grasp_stable]}
    - {origin: carry, destination: place, events: [success]}
    - {origin: place, destination: let_go, events: [success]}
    - {origin: let_go, destination: over_placed, events: [success]}
    - {origin: over_placed, destination: grasp_placed, events: [success]}
    - {origin: grasp_placed, destination: set_down, events: [success, grasp_stable]}
    - {origin: set_down, destination: spread, events: [success]}
    - {origin: spread, destination: success_end, events: [success]}
    - {origin: reopen, destination: fail_end, events: [success]}
