# The 0.3 kg slab of slide_heavy.yaml with the default friction (0.8 on the table: 0.64 of
# drag against the fingers' 1.5 x 0.8 = 1.2): the Panda's and the iiwa's fingers chattered on
# it (the force swinging across Eq. 6's band every control tick) and the slab crept behind the
# hand, ending 2.8 cm (Panda) and 5 cm (iiwa) short of its target with the slide reporting
# "at target". It must arrive.
statemachine:
  name: slide_heavy_default_friction
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: slab, shape: box, size: [0.1, 0.1, 0.04], mass: 0.3, position: [0.2, 0.58, 0.02],
         approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: hook, object: slab, distance: 0.08}
    - {name: slide, type: slide, object: slab, hand_shape: hook, path: [{position: [0.35, 0.58, 0.02]}],
       force_range: [6.0, 12.0], velocity: 0.05}
    - {name: retreat, type: move, movement: guarded, path: [{position: [0.35, 0.58, 0.2]}]}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: slide, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: slide, destination: retreat, events: [success]}
    - {origin: slide, destination: fail_end, events: [failure]}
    - {origin: slide, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: retreat, destination: success_end, events: [success]}
    - {origin: retreat, destination: fail_end, events: [{timeout: {duration: 20}}]}
