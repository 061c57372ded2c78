<?xml version="1.0" encoding="UTF-8"?>
<!--
  swarmcare Cyclone DDS 0.10 configuration for a wired LAN where multicast works.

  Select it explicitly (a service's dds-config flag, or CYCLONEDDS_URI=file://.../lan-multicast.xml);
  it is never the default. Cyclone picks the first non-loopback, multicast-capable interface by
  itself (autodetermine): no interface is named here. On a host with several interfaces, copy
  this file and replace the NetworkInterface element with one naming the robot LAN's interface,
  e.g. <NetworkInterface name="..." /> or address="<this host's LAN address>".

  Discovery is SPDP multicast (239.255.0.1), data is unicast except for topics with many readers
  (Cyclone decides per writer). Partition per team keeps each team's data off other teams' hosts.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp,asm</AllowMulticast>
      <!-- Stay below a 1500 B Ethernet MTU after IP/UDP headers: no IP fragmentation. -->
      <MaxMessageSize>1400B</MaxMessageSize>
      <FragmentSize>1344B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
