<library path="lib/libasv_estimation_nodelets">
  <class name="asv_estimation/IcNodelet" type="asv_estimation::IcNodelet"
         base_class_type="nodelet::Nodelet">
    <description>IMU-centric error-state EKF (Hitz et al. 2014, Section 2.1).</description>
  </class>
  <class name="asv_estimation/Mb3dNodelet" type="asv_estimation::Mb3dNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Model-based 3-D EKF on Fossen's model (Section 2.2).</description>
  </class>
  <class name="asv_estimation/MbcfNodelet" type="asv_estimation::MbcfNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Complementary attitude filter with a reduced model-based EKF (Section 2.3).</description>
  </class>
</library>
