"""The head camera view: the latest frame, and clicks on it as annotations
for the fits (the paper's two clicks around the valve, one on the door).
A click is kept in image pixels with the camera model of the frame it was
made on, so its ray is the one the fit uses even if newer frames arrive."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QColor, QImage, QMouseEvent, QPainter, QPen
from PySide6.QtWidgets import QWidget

from drake_director.perception.camera_model import CameraModel
from drake_director.sensor_messages import decode_image


class CameraView(QWidget):
    clicked = Signal(float, float)
    """Image pixel (u, v) of a click."""

    def __init__(self, parent: QWidget | None = None, max_clicks: int = 2):
        super().__init__(parent)
        self.max_clicks = max_clicks
        self.frame = None          # the image_t shown
        self.camera: CameraModel | None = None
        self._image: QImage | None = None
        self.clicks: list[tuple[float, float]] = []
        self.setMinimumSize(320, 240)

    def show_frame(self, msg) -> None:
        """Shows an image_t (RGB); clicks made on an older frame are cleared."""
        pixels = np.ascontiguousarray(decode_image(msg))
        if pixels.ndim != 3:
            raise ValueError("the camera view shows colour frames (FORMAT_RGB8)")
        h, w, _ = pixels.shape
        self._pixels = pixels  # QImage does not own the buffer
        self._image = QImage(self._pixels.data, w, h, 3 * w, QImage.Format.Format_RGB888)
        self.frame, self.camera = msg, CameraModel.from_message(msg)
        self.clicks = []
        self.update()

    # -- geometry: widget <-> image -------------------------------------------------------
    def _scale(self) -> tuple[float, float, float]:
        w, h = self.camera.width, self.camera.height
        s = min(self.width() / w, self.height() / h)
        return s, (self.width() - s * w) / 2, (self.height() - s * h) / 2

    def to_pixel(self, x: float, y: float) -> tuple[float, float] | None:
        if self.camera is None:
            return None
        s, ox, oy = self._scale()
        u, v = (x - ox) / s - 0.5, (y - oy) / s - 0.5
        if not (-0.5 <= u <= self.camera.width - 0.5 and -0.5 <= v <= self.camera.height - 0.5):
            return None
        return u, v

    def to_widget(self, u: float, v: float) -> QPointF:
        s, ox, oy = self._scale()
        return QPointF(ox + (u + 0.5) * s, oy + (v + 0.5) * s)

    # -- interaction ---------------------------------------------------------------------
    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.RightButton:
            self.clicks = []
            self.update()
            return
        pixel = self.to_pixel(event.position().x(), event.position().y())
        if pixel is None:
            return
        if len(self.clicks) >= self.max_clicks:
            self.clicks = []
        self.clicks.append(pixel)
        self.clicked.emit(*pixel)
        self.update()

    def ray(self, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
        """The world ray through a pixel of the shown frame."""
        if self.camera is None:
            raise ValueError("no camera frame yet: request one from the head camera")
        return self.camera.pixel_to_ray(u, v)

    def hints(self) -> dict:
        """The clicks as a fitter's hints: ``clicks`` (two) or ``click`` (one),
        with the frame they were made on."""
        if not self.clicks:
            raise ValueError("click on the camera image first")
        out = {"camera": self.frame, "clicks": [list(c) for c in self.clicks]}
        out["click"] = list(self.clicks[-1])
        return out

    def paintEvent(self, _event) -> None:
        painter = QPainter(self)
        painter.fillRect(self.rect(), QColor("#202020"))
        if self._image is not None:
            s, ox, oy = self._scale()
            painter.drawImage(self.rect().adjusted(int(ox), int(oy), -int(ox), -int(oy)), self._image)
            pen = QPen(QColor("#2ecc71"))
            pen.setWidth(2)
            painter.setPen(pen)
            points = [self.to_widget(u, v) for u, v in self.clicks]
            for p in points:
                painter.drawEllipse(p, 5, 5)
            if len(points) == 2:
                painter.drawLine(points[0], points[1])
        painter.end()
