"""Maps (normal, height, base colour): decode.py turns image bytes into texels (png16.py, jpeg.py the
fast decoders) and normal-map texels into normals, srgb.py the one sRGB table, kind.py whether a map looks
like what it is passed as, height.py height maps to normal maps."""
