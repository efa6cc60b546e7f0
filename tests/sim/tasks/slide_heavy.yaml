# A heavier slide: a 0.3 kg, 10 x 10 x 4 cm slab pressed from the top and dragged 15 cm along +x.
# Where the hand slips over it the slide must say so (its failure event leads to `lost`), never
# report the target reached while the slab stayed behind.
statemachine:
  name: slide_heavy
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: slab, shape: box, size: [0.1, 0.1, 0.04], mass: 0.3, position: [0.2, 0.58, 0.02],
         approach: [0, 0, -1], friction: 0.4}
  states:
    - {name: approach, type: move, movement: free, hand_shape: hook, object: slab, distance: 0.08}
    - {name: slide, type: slide, object: slab, hand_shape: hook, path: [{position: [0.35, 0.58, 0.02]}],
       force_range: [6.0, 12.0], velocity: 0.05}
    - {name: retreat, type: move, movement: guarded, path: [{position: [0.35, 0.58, 0.2]}]}
    - {name: success_end, type: success}
    - {name: lost, type: failure}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: slide, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: slide, destination: retreat, events: [success]}
    - {origin: slide, destination: lost, events: [failure]}
    - {origin: slide, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: retreat, destination: success_end, events: [success]}
    - {origin: retreat, destination: fail_end, events: [{timeout: {duration: 20}}]}
