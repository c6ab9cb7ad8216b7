# Seed: a generated maze and a mixed world through --set (world.random keys).
#set world.random.kind=mixed
#set world.random.sphere_radius=[0.5,1.0]
name: fuzz_random_maze
seed: 3
uav: {start: [0, 0, 2], v_max: [2, 2, 2], a_max: [1, 1, 1]}
mission: {waypoints: [[30, 0, 2]]}
world:
  random:
    kind: maze
    count: 6
    area: [5, -8, 25, 8]
    cell: 4
    thickness: 0.3
    height: [3, 5]
    clear_radius: 3
    margin: 0.5
    resolution: 0.25
    max_attempts: 20
    search_margin: 5
