<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS default participant profile of taskalloc_ros (loaded through
  FASTDDS_DEFAULT_PROFILES_FILE; set by the Makefile and by taskalloc_ros.ros_env).
  Faster participant announcements so that nodes started at the same time discover each
  other in ~0.1 s: without it discovery sometimes takes ~2.6 s.
  A short lease (0.6 s, announced every 0.15 s): a participant that dies without a word
  (SIGKILL) leaves the graph within 0.6 s, so that its publishers and services disappear and
  the simulator and the manager notice a dead node within a second (Fast DDS's default lease
  is 20 s).
  Confinement to this machine comes from ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="taskalloc_fast_discovery" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>0</sec>
              <nanosec>600000000</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>150000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>20</count>
              <period>
                <sec>0</sec>
                <nanosec>50000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
