what: 2-level HAC walks a point mass between rooms (tutorial 03)
algo: hac
env: PointFourRooms-v0
steps: 60000
overrides: {levels: 2, eval_every: 5000}
measured: {data: data/runs, config: hac2_FourRooms}
