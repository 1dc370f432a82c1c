"""One helper the checkpoint and resume tests share: every tensor of a nested state dict, by path."""

import numpy as np
import torch


def tensors(state, prefix=""):
    """(path, tensor) for every tensor or numpy array in a nested dict / list / tuple (arrays as CPU tensors)."""
    if isinstance(state, torch.Tensor):
        yield prefix, state.detach().cpu()
    elif isinstance(state, np.ndarray) and state.dtype != object:
        yield prefix, torch.from_numpy(np.ascontiguousarray(state))
    elif isinstance(state, dict):
        for k, v in state.items():
            yield from tensors(v, f"{prefix}/{k}")
    elif isinstance(state, list | tuple):
        for i, v in enumerate(state):
            yield from tensors(v, f"{prefix}/{i}")
