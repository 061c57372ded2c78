<?xml version="1.0" encoding="UTF-8"?>
<!--
  swarmcare Cyclone DDS 0.10 configuration for Wi-Fi (or any network where multicast is
  unreliable): no multicast at all, discovery by unicast to a fixed list of peer hosts.

  YOU MUST EDIT THE PEER LIST before use. The three addresses below are placeholders from
  203.0.113.0/24 (RFC 5737 TEST-NET-3, reserved for documentation): replace them with
  the addresses (or host names) of every host that runs swarmcare processes - each robot's
  computer and the supervisor host - one <Peer> per host, this host included or not (either
  works). Every host uses the same list.

  Select it explicitly (a service's dds-config flag, or CYCLONEDDS_URI=file://.../lan-unicast.xml);
  it is never the default. Cyclone picks the first non-loopback interface by itself
  (autodetermine); on a host with several interfaces, replace NetworkInterface with one naming
  the Wi-Fi interface by name or address.

  Each peer is probed on the discovery ports of participant indices 0..MaxAutoParticipantIndex
  (ParticipantIndex auto), so up to 33 processes per host of one domain find each other; raise
  both numbers together if a host runs more (10 + 2*index + 1 must stay below 250).
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>1400B</MaxMessageSize>
      <FragmentSize>1344B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <!-- EDIT: placeholders (RFC 5737 documentation range); one line per swarmcare host. -->
        <Peer address="203.0.113.11"/>
        <Peer address="203.0.113.12"/>
        <Peer address="203.0.113.20"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
