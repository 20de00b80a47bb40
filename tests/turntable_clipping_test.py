#!/usr/bin/env python3
"""turntable_clipping_test.py SHOT CUBE OUTDIR: every --turntable frame is fitted as it turns.

The cube ([-1, 1]^3) scaled to a bar 20 x 1 x 1 along x, the camera 30 away on +z looking at its
centre, flat shading under the default headlight and material. Each quarter turn about the
view-up (y) puts a face square to the view at the image's centre: the bar's side in frames 1 and
3, an end (a unit square at depth 20) in frames 2 and 4, each lit head-on (n.l = 1: 0.2*0.2 + 0.8
= 0.84 -> 214). Frame 1's range, kept for the others, spanned only the bar's depth seen side-on
(29.5 to 30.5) and cut the ends away (frame 2 was the background), with the scene's clipping
range [0.01, 1000] as without one.
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from png_pixels import centre_pixel  # noqa: E402

shot, cube, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
env = dict(os.environ)
env.pop('DISPLAY', None)
for name, camera in (('given', {'clipping_range': [0.01, 1000]}), ('fitted', {})):
    camera.update({'position': [0, 0, 30], 'focal_point': [0, 0, 0], 'view_up': [0, 1, 0]})
    scene = os.path.join(out, 'turntable-%s.json' % name)
    with open(scene, 'w') as f:
        json.dump({'transform': [{'scale': [10, 0.5, 0.5]}], 'shading': 'flat', 'camera': camera}, f)
    png = os.path.join(out, 'turntable-%s.png' % name)
    subprocess.run([shot, cube, '--scene', scene, '--size', '64x48', '--turntable', '4', '-o', png],
                   check=True, env=env)
    for frame in (1, 2, 3, 4):
        got = centre_pixel(png[:-4] + '-%04d.png' % frame)
        if any(abs(g - 214) > 1 for g in got):
            sys.exit('%s range, frame %d: centre pixel %s, want (214, 214, 214)' % (name, frame, got))
    print('ok: %s range, 4 frames lit at the centre' % name)
