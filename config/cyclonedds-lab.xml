<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for a lab network: one named interface, no multicast, discovery by unicast to
     the daemon's host. For networks (many Wi-Fi and managed switches) that drop or flood
     multicast. Each host sets two environment variables before it starts a myofem program:
       MYOFEM_DDS_INTERFACE  this host's interface on the lab network (ip -br addr), e.g. eno1
       MYOFEM_DDS_PEER       the daemon's host (address or name); on the daemon's host itself,
                             leave it unset: the others announce themselves to it
     Chosen by dds.config in myofemd.yaml, or --dds-config for the daemon and every client.
     docs/install.md, "A lab network". -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${MYOFEM_DDS_INTERFACE:-lo}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Surface frames and topology of refined meshes exceed 64 kB: let Cyclone fragment. -->
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Announce this participant to the peers every second, not Cyclone's 30 s: a client
           started before the daemon (a recorder armed first, a daemon restarted) finds it a
           second after it is up, where with 30 s it could miss a whole short recording. -->
      <SPDPInterval>1s</SPDPInterval>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${MYOFEM_DDS_PEER:-127.0.0.1}"/>
        <!-- the other myofem programs on this host (a recorder beside the acquisition) -->
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
