"""An interactive 3-D view of a rigid body moving along a route: one self-contained HTML page.

The page shows the body (a box with unequal sides, faces coloured by the body axis they are
normal to) at the current time, the three body axes Ox1 (red), Ox2 (green), Ox3 (blue) as arrows
from the centre to the unit sphere, and the traces those axes draw on the sphere over the whole
motion (the paper's Fig. 2; widest first, so traces on a shared arc all show). A time slider
and a play button move the body; the camera can be turned with the mouse or a finger.

The page needs no network: plotly's JavaScript bundle (from the installed ``plotly`` package) is
written into the page itself, and the motion is sent as plain numbers. The same inputs give the
same bytes (no random ids, fixed number formatting), so a report that contains the page stays
byte-reproducible for a given plotly version.

The page's script exposes ``window.routesearchViewer`` with ``frameCount``, ``frame()``,
``setFrame(k)``, ``play()`` and ``pause()``: what a browser test (or a curious user in the
console) needs to drive it.
"""

from __future__ import annotations

import html
import json

import numpy as np
import numpy.typing as npt

from routesearch.core.quaternions import matrix_from_quaternion
from routesearch.errors import InvalidInputError, shown

__all__ = ["MAX_FRAMES", "MAX_TRACE_POINTS", "body_frames", "viewer_html"]

#: Largest number of animation frames in a page (the samples are thinned evenly beyond it).
MAX_FRAMES = 600
#: Largest number of points per axis trace (the traces are thinned evenly beyond it).
MAX_TRACE_POINTS = 4000
#: Half-extents of the box along the body axes: unequal, so no symmetry of the box hides a turn.
BOX_HALF = (0.6, 0.36, 0.18)
#: Colours of Ox1, Ox2, Ox3, as in the paper's Fig. 2 and the static figures.
AXIS_COLOURS = ("#d62728", "#2ca02c", "#1f77b4")


def _check_samples(quaternions, times) -> tuple[np.ndarray, np.ndarray]:
    q = np.asarray(quaternions, dtype=np.float64)
    t = np.asarray(times, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] != 4 or len(q) < 2:
        raise InvalidInputError(
            f"expected shape (n, 4) with n >= 2, (w, x, y, z) scalar first, got {q.shape}",
            param="quaternions",
        )
    if t.shape != (len(q),):
        raise InvalidInputError(
            f"expected shape ({len(q)},), one time per quaternion, got {t.shape}", param="times"
        )
    if not np.all(np.isfinite(q)):
        raise InvalidInputError("must be finite numbers", param="quaternions")
    if not np.all(np.isfinite(t)):
        raise InvalidInputError("must be finite numbers", param="times")
    if np.any(np.diff(t) <= 0):
        raise InvalidInputError("must be strictly increasing", param="times")
    norms = np.linalg.norm(q, axis=1)
    if np.any(np.abs(norms - 1.0) > 1e-6):
        worst = float(np.abs(norms - 1.0).max())
        raise InvalidInputError(
            f"must be unit quaternions (|‖q‖ − 1| up to {worst:.3g})", param="quaternions"
        )
    return q / norms[:, None], t


def _thin(n: int, most: int) -> np.ndarray:
    """Indices of at most ``most`` evenly spread samples out of ``n``, first and last kept."""
    if n <= most:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, most)).astype(int))


def body_frames(
    quaternions: npt.ArrayLike, times: npt.ArrayLike, *, max_frames: int = MAX_FRAMES
) -> tuple[np.ndarray, np.ndarray]:
    """The animation frames of the view: times and rotation matrices, thinned evenly.

    Parameters
    ----------
    quaternions : array_like, shape (n, 4)
        Unit quaternions (w, x, y, z), scalar first, sampled along the motion.
    times : array_like, shape (n,)
        Sample times (s), strictly increasing.
    max_frames : int
        At most this many frames; the first and the last sample are always frames.

    Returns
    -------
    times : ndarray, shape (f,)
    matrices : ndarray, shape (f, 3, 3)
        R of each frame (body to space); body axis k in space is the column ``R[:, k]``.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 5)
    >>> q = np.stack([np.cos(t / 2), np.zeros(5), np.zeros(5), np.sin(t / 2)], axis=1)
    >>> ft, fm = body_frames(q, t, max_frames=3)
    >>> ft.tolist()
    [0.0, 0.5, 1.0]
    >>> bool(np.allclose(fm[0], np.eye(3)))
    True
    """
    q, t = _check_samples(quaternions, times)
    if max_frames < 2:
        raise InvalidInputError(
            f"expected an integer >= 2, got {shown(max_frames)}", param="max_frames"
        )
    k = _thin(len(t), max_frames)
    return t[k], matrix_from_quaternion(q[k])


def _sphere_lines() -> dict[str, list]:
    """Latitude and longitude circles of the unit sphere as one polyline with gaps (None)."""
    xs: list = []
    ys: list = []
    zs: list = []
    u = np.linspace(0, 2 * np.pi, 61)
    for lat in np.radians([-60, -30, 0, 30, 60]):
        xs += list(np.cos(lat) * np.cos(u)) + [None]
        ys += list(np.cos(lat) * np.sin(u)) + [None]
        zs += list(np.full_like(u, np.sin(lat))) + [None]
    v = np.linspace(-np.pi / 2, np.pi / 2, 31)
    for lon in np.radians(np.arange(0, 180, 30)):
        for sign in (1, -1):
            xs += list(sign * np.cos(v) * np.cos(lon)) + [None]
            ys += list(sign * np.cos(v) * np.sin(lon)) + [None]
            zs += list(np.sin(v)) + [None]
    return {"x": _r(xs), "y": _r(ys), "z": _r(zs)}


def _r(values, digits: int = 5) -> list:
    """Numbers rounded for the page (fixed digits, no -0.0), None kept as a gap."""
    out: list[int | float | None] = []
    for v in values:
        if v is None:
            out.append(None)
        else:
            x = round(float(v), digits) + 0.0
            out.append(int(x) if x == int(x) else x)
    return out


def _payload(
    q: np.ndarray,
    t: np.ndarray,
    *,
    node_times: np.ndarray | None,
    node_labels: list[str] | None,
    max_frames: int,
) -> dict:
    k_trace = _thin(len(t), MAX_TRACE_POINTS)
    traces = matrix_from_quaternion(q[k_trace])
    ft, fm = body_frames(q, t, max_frames=max_frames)
    nodes = None
    if node_times is not None:
        # The node orientations are the samples nearest to the node times.
        idx = np.clip(np.searchsorted(t, node_times), 0, len(t) - 1)
        prev = np.clip(idx - 1, 0, len(t) - 1)
        idx = np.where(np.abs(t[prev] - node_times) < np.abs(t[idx] - node_times), prev, idx)
        nodes = matrix_from_quaternion(q[idx])
    return {
        "times": _r(ft, 6),
        # R row-major per frame, 9 numbers each
        "frames": [_r(m.ravel(), 6) for m in fm],
        "traces": [
            {"x": _r(traces[:, 0, k]), "y": _r(traces[:, 1, k]), "z": _r(traces[:, 2, k])}
            for k in range(3)
        ],
        "nodes": None
        if nodes is None
        else [
            {"x": _r(nodes[:, 0, k]), "y": _r(nodes[:, 1, k]), "z": _r(nodes[:, 2, k])}
            for k in range(3)
        ],
        "nodeTimes": None if node_times is None else _r(node_times, 6),
        "nodeLabels": node_labels,
        "sphere": _sphere_lines(),
        "box": list(BOX_HALF),
        "colours": list(AXIS_COLOURS),
    }


def viewer_html(
    quaternions: npt.ArrayLike,
    times: npt.ArrayLike,
    *,
    title: str = "Rigid body along the route",
    node_times: npt.ArrayLike | None = None,
    node_labels: list[str] | None = None,
    max_frames: int = MAX_FRAMES,
    seconds_per_unit: float = 1.0,
) -> str:
    """A self-contained HTML page with the interactive 3-D view of the motion.

    Parameters
    ----------
    quaternions : array_like, shape (n, 4)
        Unit quaternions (w, x, y, z), scalar first, sampled densely along the motion (q and −q
        give the same picture).
    times : array_like, shape (n,)
        Sample times (s), strictly increasing.
    title : str
        Heading of the page.
    node_times : array_like, shape (m,), optional
        Times of the route's nodes: marked with dots on the traces and used for the step read-out.
    node_labels : list of str, optional
        Names of the nodes (e.g. ``"λ(3)"``), one per node time; the read-out then names the step.
    max_frames : int
        Animation frames (the samples are thinned evenly beyond it).
    seconds_per_unit : float
        Playback: real seconds per time unit of the motion.

    Returns
    -------
    str
        The page (UTF-8 text, a few MB: plotly's bundle is inside).

    Examples
    --------
    >>> t = np.linspace(0.0, 2.0, 41)
    >>> q = np.stack([np.cos(t / 2), np.zeros(41), np.zeros(41), np.sin(t / 2)], axis=1)
    >>> page = viewer_html(q, t, node_times=[0.0, 2.0], node_labels=["a", "b"])
    >>> page.startswith("<!DOCTYPE html>") and "routesearchViewer" in page
    True
    >>> page == viewer_html(q, t, node_times=[0.0, 2.0], node_labels=["a", "b"])  # same bytes
    True
    """
    q, t = _check_samples(quaternions, times)
    nt = None
    if node_times is not None:
        nt = np.asarray(node_times, dtype=np.float64).ravel()
        if not np.all(np.isfinite(nt)):
            raise InvalidInputError("must be finite numbers", param="node_times")
    if node_labels is not None and (nt is None or len(node_labels) != len(nt)):
        raise InvalidInputError("expected one label per node time", param="node_labels")
    if not seconds_per_unit > 0:
        raise InvalidInputError(
            f"expected > 0, got {shown(seconds_per_unit)}", param="seconds_per_unit"
        )
    payload = _payload(q, t, node_times=nt, node_labels=node_labels, max_frames=max_frames)
    payload["secondsPerUnit"] = float(seconds_per_unit)
    from plotly import __version__ as plotly_version
    from plotly.offline import get_plotlyjs

    data = json.dumps(payload, separators=(",", ":"), ensure_ascii=False)
    # "</" inside a script would end it early; JSON allows the escaped form.
    data = data.replace("</", "<\\/")
    return _PAGE.format(
        title=html.escape(title),
        plotly_version=html.escape(plotly_version),
        plotly_js=get_plotlyjs(),
        data=data,
        script=_SCRIPT,
    )


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
html, body {{ margin: 0; padding: 0; }}
body {{ font-family: system-ui, sans-serif; color: #222; max-width: 60rem; margin: 0 auto;
       padding: 0.5rem; box-sizing: border-box; }}
h1 {{ font-size: 1.15rem; margin: 0.4rem 0; }}
#view {{ width: 100%; height: min(78vh, 40rem); min-height: 18rem; }}
.controls {{ display: flex; flex-wrap: wrap; align-items: center; gap: 0.5rem; }}
.controls input[type=range] {{ flex: 1 1 12rem; min-width: 0; }}
.controls button {{ font-size: 1rem; min-width: 5.5rem; padding: 0.35rem 0.6rem; }}
#readout {{ font-variant-numeric: tabular-nums; flex: 1 1 100%; }}
.legend span {{ margin-right: 0.8rem; }}
p {{ line-height: 1.4; }}
</style>
</head>
<body>
<h1>{title}</h1>
<div class="controls">
<button id="play" type="button" aria-label="play or pause">Play</button>
<input id="slider" type="range" min="0" max="0" step="1" value="0" aria-label="time">
<span id="readout"></span>
</div>
<div id="view"></div>
<p class="legend"><span style="color:#d62728">&#9632; Ox1</span>
<span style="color:#2ca02c">&#9632; Ox2</span><span style="color:#1f77b4">&#9632; Ox3</span>
body axes: arrows from the centre to the unit sphere; lines: the traces they draw over the
whole motion; dots: the route's nodes. Drag to turn the view.</p>
<p><small>Offline page: plotly.js {plotly_version} is embedded; nothing is fetched.</small></p>
<script>{plotly_js}</script>
<script>
var ROUTESEARCH_DATA = {data};
{script}
</script>
</body>
</html>
"""

_SCRIPT = r"""
(function () {
  var D = ROUTESEARCH_DATA;
  var n = D.times.length;
  var hx = D.box[0], hy = D.box[1], hz = D.box[2];
  var corners = [];
  [-1, 1].forEach(function (sx) { [-1, 1].forEach(function (sy) { [-1, 1].forEach(function (sz) {
    corners.push([sx * hx, sy * hy, sz * hz]); }); }); });
  // Two triangles per face, faces ordered x-, x+, y-, y+, z-, z+ (corner = 4ix + 2iy + iz).
  var tri = [[0,1,3],[0,3,2],[4,5,7],[4,7,6],[0,1,5],[0,5,4],[2,3,7],[2,7,6],
             [0,2,6],[0,6,4],[1,3,7],[1,7,5]];
  var faceColour = tri.map(function (_, k) { return D.colours[Math.floor(k / 4)]; });
  function rot(m, v) {
    return [m[0]*v[0] + m[1]*v[1] + m[2]*v[2], m[3]*v[0] + m[4]*v[1] + m[5]*v[2],
            m[6]*v[0] + m[7]*v[1] + m[8]*v[2]];
  }
  function bodyXYZ(k) {
    var m = D.frames[k], p = corners.map(function (c) { return rot(m, c); });
    return {x: p.map(function (v) { return v[0]; }), y: p.map(function (v) { return v[1]; }),
            z: p.map(function (v) { return v[2]; })};
  }
  function arrow(k, a) {
    var m = D.frames[k];
    return {x: [0, m[a]], y: [0, m[3 + a]], z: [0, m[6 + a]]};
  }
  var traces = [{type: 'scatter3d', mode: 'lines', x: D.sphere.x, y: D.sphere.y, z: D.sphere.z,
                 line: {color: '#c8c8c8', width: 1}, hoverinfo: 'skip', showlegend: false}];
  for (var a = 0; a < 3; a++) {
    traces.push({type: 'scatter3d', mode: 'lines', name: 'Ox' + (a + 1) + ' trace',
                 x: D.traces[a].x, y: D.traces[a].y, z: D.traces[a].z,
                 line: {color: D.colours[a], width: [6, 4, 2][a]}, opacity: 0.8,
                 hoverinfo: 'skip'});
  }
  if (D.nodes) {
    for (var b = 0; b < 3; b++) {
      traces.push({type: 'scatter3d', mode: 'markers', name: 'Ox' + (b + 1) + ' nodes',
                   x: D.nodes[b].x, y: D.nodes[b].y, z: D.nodes[b].z, showlegend: false,
                   marker: {color: D.colours[b], size: 3}, hoverinfo: 'skip'});
    }
  }
  var bodyIndex = traces.length;
  var b0 = bodyXYZ(0);
  traces.push({type: 'mesh3d', name: 'body', x: b0.x, y: b0.y, z: b0.z,
               i: tri.map(function (t) { return t[0]; }), j: tri.map(function (t) { return t[1]; }),
               k: tri.map(function (t) { return t[2]; }), facecolor: faceColour,
               opacity: 0.6, flatshading: true,
               lighting: {ambient: 0.85, diffuse: 0.35, specular: 0.05}, hoverinfo: 'skip',
               showlegend: false});
  for (var c = 0; c < 3; c++) {
    var ar = arrow(0, c);
    traces.push({type: 'scatter3d', mode: 'lines+markers', name: 'Ox' + (c + 1),
                 x: ar.x, y: ar.y, z: ar.z, line: {color: D.colours[c], width: 7},
                 marker: {size: [0, 5], color: D.colours[c]}, showlegend: false,
                 hoverinfo: 'skip'});
  }
  var axis = {range: [-1.25, 1.25], showbackground: false, zeroline: false,
              showgrid: false, showticklabels: false, title: {text: ''}, showspikes: false};
  var layout = {margin: {l: 0, r: 0, t: 0, b: 0}, showlegend: false, uirevision: 'keep',
                scene: {aspectmode: 'cube', xaxis: axis, yaxis: axis, zaxis: axis,
                        camera: {eye: {x: 1.05, y: 0.85, z: 0.6}}}};
  var view = document.getElementById('view');
  var slider = document.getElementById('slider');
  var button = document.getElementById('play');
  var readout = document.getElementById('readout');
  slider.max = String(n - 1);
  var current = 0, timer = null;
  function stepText(t) {
    if (!D.nodeTimes || !D.nodeLabels) { return ''; }
    var k = 0;
    while (k + 1 < D.nodeTimes.length - 1 && t >= D.nodeTimes[k + 1]) { k++; }
    return ', step ' + (k + 1) + ': ' + D.nodeLabels[k] + ' \u2192 ' + D.nodeLabels[k + 1];
  }
  function setFrame(k) {
    k = Math.max(0, Math.min(n - 1, Math.round(k)));
    current = k;
    slider.value = String(k);
    var bx = bodyXYZ(k), a0 = arrow(k, 0), a1 = arrow(k, 1), a2 = arrow(k, 2);
    Plotly.restyle(view, {x: [bx.x, a0.x, a1.x, a2.x], y: [bx.y, a0.y, a1.y, a2.y],
                          z: [bx.z, a0.z, a1.z, a2.z]},
                   [bodyIndex, bodyIndex + 1, bodyIndex + 2, bodyIndex + 3]);
    readout.textContent = 't = ' + D.times[k].toFixed(2) + ' s of ' +
      D.times[n - 1].toFixed(2) + ' s' + stepText(D.times[k]);
  }
  function pause() {
    if (timer !== null) { clearInterval(timer); timer = null; }
    button.textContent = 'Play';
  }
  function play() {
    if (timer !== null) { return; }
    if (current >= n - 1) { setFrame(0); }
    var span = D.times[n - 1] - D.times[0];
    var ms = Math.max(16, 1000 * D.secondsPerUnit * span / Math.max(1, n - 1));
    button.textContent = 'Pause';
    timer = setInterval(function () {
      if (current >= n - 1) { pause(); return; }
      setFrame(current + 1);
    }, ms);
  }
  button.addEventListener('click', function () {
    if (timer === null) { play(); } else { pause(); }
  });
  slider.addEventListener('input', function () { pause(); setFrame(Number(slider.value)); });
  Plotly.newPlot(view, traces, layout, {responsive: true, displaylogo: false}).then(function () {
    setFrame(0);
    window.routesearchViewer = {frameCount: n, bodyIndex: bodyIndex, frame: function () {
      return current; }, setFrame: setFrame, play: play, pause: pause};
  });
})();
"""
