<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile: UDP on the loopback interface only, no other transport (no shared memory,
  no other interface). Used by the Makefile, the tests, the demo and the benchmarks through
  FASTRTPS_DEFAULT_PROFILES_FILE / FASTDDS_DEFAULT_PROFILES_FILE; a deployment points those at
  its own profile instead (README, "DDS on loopback").
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>oei_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="oei_loopback_only" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>oei_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
