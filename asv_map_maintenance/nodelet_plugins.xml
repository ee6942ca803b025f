<library path="lib/libasv_map_maintenance_nodelet">
  <class name="asv_map_maintenance/MapMaintenanceNodelet"
         type="asv_map_maintenance::MapMaintenanceNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      ICP registration of each /laser/sweep against the global map, per-point P(dynamic), map
      publications and map services.
    </description>
  </class>
</library>
