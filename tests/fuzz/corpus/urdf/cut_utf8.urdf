<?xml version="1.0"?>
<robot name="two_joints">
  <link name="world"/>
  <link name="upperÇ