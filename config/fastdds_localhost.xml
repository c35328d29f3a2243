<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS default participant profile of taskalloc_ros (loaded through
  FASTDDS_DEFAULT_PROFILES_FILE; set by the Makefile and by taskalloc_ros.ros_env).
  Faster participant announcements so that nodes started at the same time discover each
  other in ~0.1 s: without it discovery sometimes takes ~2.6 s.
  Confinement to this machine comes from ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="taskalloc_fast_discovery" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <initialAnnouncements>
              <count>20</count>
              <period>
                <sec>0</sec>
                <nanosec>50000000</nanosec>
              </period>
            </initialAnnouncements>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
