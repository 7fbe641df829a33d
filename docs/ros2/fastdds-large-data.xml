<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS (rclpy's RMW in PyPI's ROS 2 wheels) for quadsim's large messages: depth images and
  lidar clouds of a megabyte and more travel in hundreds of UDP fragments at once, and the
  operating system's default socket receive buffer (net.core.rmem_default, 208 KiB on Linux)
  overflows under them; the sample is then lost, and RustDDS's repair does not recover it.
  This profile gives the participant's UDP transport a 4 MiB receive buffer (within
  net.core.rmem_max). Use it with:

    export FASTDDS_DEFAULT_PROFILES_FILE=docs/ros2/fastdds-large-data.xml

  (docs/ros2.md, "Large messages").
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_large_data</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
        <sendBufferSize>4194304</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="quadsim_large_data" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>udp_large_data</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
