"""glTF 2.0 / GLB: reader.py reads the file (container.py its buffers and accessors, schema.py its JSON),
mesh.py makes the Mesh, texture_transform.py what the materials ask beyond an image; writer.py writes GLB."""
