<?xml version="1.0" encoding="UTF-8"?>
<!--
  swarmcare default Cyclone DDS 0.10 configuration: every byte stays on loopback.

  Used by every local run and test unless a flag or CYCLONEDDS_URI names another file
  (swarmcare::transport::SelectCycloneConfig). It binds to 127.0.0.1 only, never sends multicast,
  and discovers peers by unicast SPDP to 127.0.0.1: with ParticipantIndex "auto" each participant
  takes the lowest free index i on this host and listens on the unicast discovery port
  7400 + 250*domain + 10 + 2*i; peers without a port are probed on every index up to
  MaxAutoParticipantIndex, so up to 101 processes (indices 0..100) of one domain find each other
  (a simulation of 8 teams x 2 robots needs 16 robot nodes + 16 perception services + simulator +
  supervisors + tools, well below that). Port arithmetic: 10 + 2*100 + 1 < 250, so domains never
  overlap.

  Domain Id="any": the same file serves every domain id (each test suite uses its own).
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Loopback has a 64 kB MTU: large messages cut a 640x480 depth frame (600 kB) into
           ~10 datagrams instead of ~460 with the 1344 B default fragments. -->
      <MaxMessageSize>65000B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- Re-announce every 5 s (default 30 s): a participant dropped by a peer (its lease ran out
           while the machine was overloaded) is found again within 5 s. 30 s was tried for the
           8-team real-time run: fewer missed deadlines in alternating runs, but the gain did not
           hold up in later runs (bench/scale/README.md). -->
      <SPDPInterval>5s</SPDPInterval>
    </Discovery>
    <!-- Real-time runs (bench/scale/README.md): the robot nodes and the simulator run at
         SCHED_FIFO, and every Cyclone thread inherits that unless named here. Discovery and
         housekeeping (dq.builtins: SPDP/SEDP processing, recv: the discovery socket, gc: lease
         checks and cleanup, tev: heartbeats, acknacks, SPDP sends) run time-shared instead, so
         a 19 ms burst of discovery work can no longer hold the 16 nodes' CPU at real-time
         priority; the data path (recvUC, the services' own threads) keeps the priority.
         Processes at normal scheduling (lockstep, tests) are unaffected. -->
    <Threads>
      <Thread name="dq.builtins"><Scheduling><Class>timeshare</Class><Priority>0</Priority></Scheduling></Thread>
      <Thread name="recv"><Scheduling><Class>timeshare</Class><Priority>0</Priority></Scheduling></Thread>
      <Thread name="gc"><Scheduling><Class>timeshare</Class><Priority>0</Priority></Scheduling></Thread>
    </Threads>
    <Internal>
      <!-- Room for a few depth frames in flight per socket; Cyclone warns (and carries on) when
           the kernel's net.core.rmem_max caps it lower. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
