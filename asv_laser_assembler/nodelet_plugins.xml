<library path="lib/libasv_laser_assembler_nodelets">
  <class name="asv_laser_assembler/AssemblerNodelet" type="asv_laser_assembler::AssemblerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Nodding-laser assembler: /laser/scan + /laser/encoder + TF -> /laser/sweep (PointCloud2 per
      sweep with x y z intensity t_offset origin_x origin_y origin_z), every beam with its own pose.
    </description>
  </class>
</library>
