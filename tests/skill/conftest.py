import os

os.environ.setdefault("MUJOCO_GL", "egl")  # dm_control imports a GL backend; nothing here renders
