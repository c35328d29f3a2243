<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS default participant profile of taskalloc_ros (loaded through
  FASTRTPS_DEFAULT_PROFILES_FILE / FASTDDS_DEFAULT_PROFILES_FILE, with
  ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT so that ROS 2 applies it as it is; both set by
  the Makefile and by taskalloc_ros.ros_env).

  - Confined to this machine: one UDPv4 transport on the loopback interface only, discovery by
    unicast to 127.0.0.1 (the participants' well-known ports), no multicast.
  - No shared-memory transport. Fast DDS 2.14's shared memory does not recover when a process
    is killed without a word (SIGKILL): a respawned node then sometimes never becomes visible
    to a live one, or a live one stops answering (eProsima/Fast-DDS#5053, #5469; seen here in
    the respawn test). Over UDP a killed node's sockets close with it.
  - Faster participant announcements, so that nodes started at the same time discover each
    other in ~0.1 s (without it discovery sometimes takes ~2.6 s).
  - A short lease (0.6 s, announced every 0.15 s): a participant that dies without a word
    leaves the graph within 0.6 s, so that its publishers and services disappear and the
    simulator and the manager notice a dead node within a second (Fast DDS's default lease
    is 20 s).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>taskalloc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- participants 0..31 of a domain on this machine are reached by discovery -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="taskalloc_fast_discovery" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>taskalloc_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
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
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
