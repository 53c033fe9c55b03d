<?xml version="1.0"?>
<package format="2">
  <name>quad_drake</name>
  <version>0.1.0</version>
  <description>Quadruped robot description for quad_drake (Li, Xiao, Ge).</description>
  <maintainer email="quad-drake@example.org">quad_drake developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
