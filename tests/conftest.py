import os

# Tests run at the smoke budget unless told otherwise.
os.environ.setdefault("HRL_EDU_BUDGET", "smoke")
