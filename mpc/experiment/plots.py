"""Experiment stage: small PNG charts drawn with Pillow (no matplotlib): Figs. 12 and 17."""

from __future__ import annotations

import io
import math
from collections.abc import Sequence

from PIL import Image, ImageDraw, ImageFont

__all__ = ["bar_chart", "mean_std_chart"]

COLORS = [(52, 101, 164), (204, 0, 0), (78, 154, 6), (245, 121, 0), (117, 80, 123)]
W, H = 900, 460
LEFT, RIGHT, TOP, BOTTOM = 70, 20, 50, 90


def _font() -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    return ImageFont.load_default()


def _png(img: Image.Image) -> bytes:
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def _axes(draw: ImageDraw.ImageDraw, title: str, ylabel: str, ymax: float,
          ticks: Sequence[float]) -> None:
    font = _font()
    x0, y0, x1, y1 = LEFT, TOP, W - RIGHT, H - BOTTOM
    draw.text((LEFT, 15), title, fill="black", font=font)
    draw.text((5, TOP - 25), ylabel, fill="black", font=font)
    for t in ticks:
        y = y1 - (y1 - y0) * t / ymax
        draw.line([(x0, y), (x1, y)], fill=(225, 225, 225))
        draw.text((x0 - 45, y - 6), f"{t:g}", fill="black", font=font)
    draw.line([(x0, y0), (x0, y1), (x1, y1)], fill="black", width=1)


def _legend(draw: ImageDraw.ImageDraw, series: Sequence[str]) -> None:
    x = W - RIGHT - 130 * len(series)
    for k, name in enumerate(series):
        draw.rectangle([x + 130 * k, 18, x + 130 * k + 12, 30], fill=COLORS[k % len(COLORS)])
        draw.text((x + 130 * k + 18, 18), name, fill="black", font=_font())


def bar_chart(groups: Sequence[tuple[str, Sequence[float]]], series: Sequence[str],
              title: str, ylabel: str, ymax: float = 1.0) -> bytes:
    """Grouped bars (one group per label, one bar per series), values in [0, ymax]; PNG bytes."""
    img = Image.new("RGB", (W, H), "white")
    draw = ImageDraw.Draw(img)
    _axes(draw, title, ylabel, ymax, [ymax * k / 5 for k in range(6)])
    _legend(draw, series)
    x0, y1 = LEFT, H - BOTTOM
    span = (W - RIGHT - LEFT) / max(1, len(groups))
    bar = span * 0.8 / max(1, len(series))
    for g, (label, values) in enumerate(groups):
        gx = x0 + g * span + span * 0.1
        for k, v in enumerate(values):
            top = y1 - (y1 - TOP) * max(0.0, min(v, ymax)) / ymax
            draw.rectangle([gx + k * bar, top, gx + (k + 1) * bar - 2, y1],
                           fill=COLORS[k % len(COLORS)])
        draw.text((gx, y1 + 8 + 12 * (g % 2)), label[:14], fill="black", font=_font())
    return _png(img)


def mean_std_chart(xs: Sequence[float], series: Sequence[tuple[str, Sequence[float],
                                                               Sequence[float]]],
                   title: str, xlabel: str, ylabel: str) -> bytes:
    """Lines of means with +-std error bars, one per (name, means, stds); PNG bytes."""
    img = Image.new("RGB", (W, H), "white")
    draw = ImageDraw.Draw(img)
    tops = [m + s for _, ms, ss in series for m, s in zip(ms, ss, strict=True)
            if not (math.isnan(m) or math.isnan(s))]
    ymax = _nice(max(tops, default=1.0))
    _axes(draw, title, ylabel, ymax, [ymax * k / 5 for k in range(6)])
    _legend(draw, [name for name, _, _ in series])
    x0, x1, y0, y1 = LEFT + 30, W - RIGHT - 30, TOP, H - BOTTOM
    lo, hi = min(xs), max(xs)

    def px(x: float) -> float:
        return x0 + (x1 - x0) * ((x - lo) / (hi - lo) if hi > lo else 0.5)

    def py(y: float) -> float:
        return y1 - (y1 - y0) * max(0.0, min(y, ymax)) / ymax

    for x in xs:
        draw.text((px(x) - 3, y1 + 8), f"{x:g}", fill="black", font=_font())
    draw.text(((x0 + x1) / 2 - 60, y1 + 30), xlabel, fill="black", font=_font())
    for k, (_, means, stds) in enumerate(series):
        color = COLORS[k % len(COLORS)]
        shift = (k - (len(series) - 1) / 2) * 6
        pts = [(px(x) + shift, py(m)) for x, m in zip(xs, means, strict=True)
               if not math.isnan(m)]
        if len(pts) > 1:
            draw.line(pts, fill=color, width=2)
        for x, m, s in zip(xs, means, stds, strict=True):
            if math.isnan(m):
                continue
            cx = px(x) + shift
            draw.line([(cx, py(m - s)), (cx, py(m + s))], fill=color, width=1)
            draw.ellipse([cx - 3, py(m) - 3, cx + 3, py(m) + 3], fill=color)
    return _png(img)


def _nice(v: float) -> float:
    """A round axis maximum at or above v."""
    for step in (1, 2, 5, 10, 20, 50, 100, 200, 500):
        if v <= step:
            return float(step)
    return float(v)
