"""Offscreen pictures of the twin (MuJoCo's renderer, headless through EGL by default).

``Filmer`` is a walker frame callback that renders every ``every``-th frame
from a camera that follows the trunk; ``gif_bytes`` turns the images into an
animated GIF. A machine without a headless GL gets a one-line error naming
what to try.
"""

from __future__ import annotations

import io

import numpy as np

from dogbot.errors import DogbotError
from dogbot.legtables import FRAME_S
from dogbot.twin.engine import mujoco
from dogbot.twin.walker import FrameRecord, Walker

NO_RENDERER = ("MuJoCo cannot render offscreen here ({reason}); try MUJOCO_GL=egl, or "
               "apt-get install libosmesa6 and MUJOCO_GL=osmesa")


class Filmer:
    def __init__(self, walker: Walker, *, every: int = 2, width: int = 400, height: int = 300) -> None:
        mj = mujoco()
        self.walker = walker
        self.every = every
        self.images: list[np.ndarray] = []
        self._count = 0
        try:
            self.renderer = mj.Renderer(walker.model, height, width)
        except Exception as error:  # the GL backends raise their own types
            raise DogbotError(NO_RENDERER.format(reason=str(error).splitlines()[0] if str(error) else type(error).__name__)) from None
        self.camera = mj.MjvCamera()
        self.camera.type = mj.mjtCamera.mjCAMERA_TRACKING
        self.camera.trackbodyid = walker.twin.trunk
        self.camera.distance = 0.9
        self.camera.elevation = -25.0
        self.camera.azimuth = 135.0

    def __call__(self, record: FrameRecord) -> None:
        self._count += 1
        if self._count % self.every == 0:
            self.renderer.update_scene(self.walker.data, self.camera)
            self.images.append(self.renderer.render().copy())

    def gif_bytes(self) -> bytes:
        from PIL import Image  # matplotlib's own dependency

        frames = [Image.fromarray(image) for image in self.images]
        buffer = io.BytesIO()
        frames[0].save(buffer, format="GIF", save_all=True, append_images=frames[1:], loop=0,
                       duration=round(self.every * FRAME_S * 1000))
        return buffer.getvalue()

    def close(self) -> None:
        self.renderer.close()
