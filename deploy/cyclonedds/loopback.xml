<!-- GraphProx on one host: the config every process uses when CYCLONEDDS_URI
     is not set (built into common/transport/dds_domain.cc; transport_test
     checks the two agree). Loopback only: nothing reaches a real network card.
     The message and fragment sizes raised 1 MB reliable throughput on
     loopback from about 530 to 840 MB/s; 64 participant indices let up to 64
     GraphProx processes share one host (Cyclone's default of 9 stops the tenth). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>65000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
