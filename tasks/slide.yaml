# Slide (Eq. 6): press the object from the top with a hook-shaped hand and slide it across the
# table to a target. Needs a wrist force-torque sensor: it maps on uji (and panda), not on melfa.
statemachine:
  name: slide
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: book, shape: box, size: [0.08, 0.08, 0.03], mass: 0.2,
         position: [0.2, 0.6, 0.015], approach: [0, 0, -1], friction: 0.4}
  states:
    - name: approach
      type: move
      movement: free
      hand_shape: hook
      object: book
      distance: 0.08
    - name: slide_object
      type: slide
      object: book
      hand_shape: hook
      path:
        - position: [0.2, 0.48, 0.015]
      force_range: [6.0, 12.0]
      velocity: 0.05
    - name: retreat
      type: move
      movement: guarded
      path:
        - position: [0.2, 0.48, 0.2]
    - name: success_end
      type: success
    - name: fail_end
      type: failure
  transitions:
    - {origin: approach, destination: slide_object, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: slide_object, destination: retreat, events: [success]}
    - {origin: slide_object, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: slide_object, destination: fail_end, events: [hardware_failure]}
    - {origin: retreat, destination: success_end, events: [success]}
    - {origin: retreat, destination: fail_end, events: [{timeout: {duration: 10}}]}
