"""Scene checks: the cross-field errors that refuse a scene and the warnings that flag a doubtful one.

They need geometry and theory (gaps, hydrostatics, wave and sloshing theory), so they sit above the schema:
``load_scene`` = parse (:mod:`taichi_mps.scene.parse`), then check (:mod:`.problems`).
"""
