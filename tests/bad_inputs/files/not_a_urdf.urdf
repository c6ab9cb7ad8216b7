Just some text.
This file has a .urdf extension but it is not XML.
