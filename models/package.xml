<?xml version="1.0"?>
<package format="2">
  <name>drake_director_models</name>
  <version>0.1.0</version>
  <description>Robot and world models of drake-director.</description>
  <maintainer email="drake-director@example.invalid">drake-director developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
