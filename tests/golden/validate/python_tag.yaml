statemachine:
  states:
    - name: a
      type: !!python/object/apply:os.system ["echo pwned"]
