# A walker: one round ground mode, for planning on plain grids against A* (scripts/planner/*.py).
modes:
  - name: walker
    kind: ground
    footprint: {shape: cylinder, radius: 0.1, height: 1.0}
    speed: {ground: 1.0, rough: 1.0}
    max_step: 0.5
