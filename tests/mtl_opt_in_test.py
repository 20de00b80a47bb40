#!/usr/bin/env python3
"""mtl_opt_in_test.py SHOT [APP]: an OBJ's material library is used only under --mtl.

Writes a unit quad facing +z whose OBJ names red.mtl (Ka 0 0 0, Kd 1 0 0), and a scene with the
camera on +z looking at it under the default headlight (camera frame, at infinity, from +z).
At the image's centre n.l = 1, so by the contract's equation:
  without --mtl (OpenGL's default material): a_m A_global + d_m d_i = 0.2*0.2 + 0.8 = 0.84
    -> 214 in each channel;
  with --mtl (the MTL's Ka 0, Kd red):      0*0.2 + (1, 0, 0)          -> (255, 0, 0).
Given APP (the desktop app, under xvfb-run), it is checked the same way through --screenshot.
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from png_pixels import centre_pixel  # noqa: E402


def check(label, png, want):
    got = centre_pixel(png)
    if any(abs(g - w) > 1 for g, w in zip(got, want)):
        sys.exit('%s: centre pixel %s, want %s' % (label, got, want))
    print('ok: %s %s' % (label, got))


def main():
    shot = sys.argv[1]
    app = sys.argv[2] if len(sys.argv) > 2 else None
    with tempfile.TemporaryDirectory(prefix='mtl_opt_in_') as d:
        run(shot, app, d)


def run(shot, app, d):
    open(os.path.join(d, 'red.mtl'), 'w').write('newmtl red\nKa 0 0 0\nKd 1 0 0\n')
    open(os.path.join(d, 'quad.obj'), 'w').write(
        'mtllib red.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl red\nf 1 2 3 4\n')
    scene = os.path.join(d, 'scene.json')
    open(scene, 'w').write('{"mesh": "quad.obj", "camera": {"position": [0, 0, 5], '
                           '"focal_point": [0, 0, 0], "view_up": [0, 1, 0]}}')
    default, red = (214, 214, 214), (255, 0, 0)
    env = dict(os.environ)
    env.pop('DISPLAY', None)
    if app is None:
        for flags, want in (([], default), (['--mtl'], red)):
            out = os.path.join(d, 'shot%s.png' % ('-mtl' if flags else ''))
            subprocess.run([shot, '--scene', scene, '--size', '64x48', '-o', out] + flags,
                           check=True, env=env)
            check('meshlit-shot ' + ' '.join(flags), out, want)
    else:
        for flags, want in (([], default), (['--mtl'], red)):
            out = os.path.join(d, 'app%s.png' % ('-mtl' if flags else ''))
            subprocess.run(['xvfb-run', '-a', '-s', '-screen 0 1280x1024x24', app, '--size', '64x48',
                            '--screenshot', out] + flags + [scene], check=True)
            check('meshlit ' + ' '.join(flags), out, want)


main()
