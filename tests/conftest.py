import os

# Tests run at the smoke budget unless told otherwise.
os.environ.setdefault("HRL_EDU_BUDGET", "smoke")
import torch

torch.set_num_threads(1)  # small nets: one thread is faster and steadier on 2 shared cores
