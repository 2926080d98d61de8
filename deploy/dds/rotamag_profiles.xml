<?xml version="1.0" encoding="UTF-8" ?>
<!--
  rotamag Fast DDS 2.9 profiles (docs/dds.md explains every choice).

  Participants
    rotamag.participant                  DEFAULT. Everything stays on this machine: shared memory plus UDPv4 bound
                                         to 127.0.0.1 only, no multicast at all (discovery by unicast initial peers
                                         on loopback).
    rotamag.participant.shm_only         OPT-IN. Shared memory only, discovery included: no socket at all (faster;
                                         worse recovery of a killed and restarted service, docs/dds.md).
    rotamag.participant.lab              OPT-IN. Lab network: SPDP multicast restricted to ONE interface (the
                                         whitelisted address below; edit it to your lab NIC's address).
    rotamag.participant.discovery_client OPT-IN. Discovery-server client (server: fastdds discovery -i 0 -l <ip> -p 11811).
    rotamag.participant.secure           OPT-IN. rotamag.participant with DDS-Security (docs/security.md).
  Select one with ROTAMAG_DDS_PARTICIPANT_PROFILE=<name>; point at another file with ROTAMAG_DDS_PROFILES=<path>.

  Endpoints: rotamag.<role>.writer / rotamag.<role>.reader for role in command, setpoint, stream, state, frame.
  Every QoS a role depends on is set on BOTH sides (Fast DDS defaults differ between writer and reader).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Shared memory: user data between processes of this host. The segment holds several camera frames
           (CameraFrame is up to 1 228 800 B of pixels) so a frame never waits for segment space. -->
      <transport_descriptor>
        <transport_id>rotamag.shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
        <port_queue_capacity>512</port_queue_capacity>
        <healthy_check_timeout_ms>1000</healthy_check_timeout_ms>
      </transport_descriptor>

      <!-- UDPv4 on loopback only: discovery and any user data that cannot use SHM / data-sharing.
           maxInitialPeersRange: an initial peer without a port is expanded to the metatraffic ports of
           participant ids 0..N-1 (Fast DDS default N = 4, too few for a bench of ~12 processes plus CLI tools). -->
      <transport_descriptor>
        <transport_id>rotamag.udp.loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <TTL>1</TTL>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>

      <!-- OPT-IN lab network: UDPv4 restricted to ONE interface. Replace 192.168.50.10 by the address of the lab NIC
           of this host (ip -br addr). TTL 1: multicast stays on the lab segment. -->
      <transport_descriptor>
        <transport_id>rotamag.udp.lab</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <TTL>1</TTL>
        <interfaceWhiteList>
          <address>192.168.50.10</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- ===================================== participants ===================================== -->

    <participant profile_name="rotamag.participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rotamag.shm</transport_id>
          <transport_id>rotamag.udp.loopback</transport_id>
        </userTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- A peer that dies without saying goodbye is dropped after 3 s; announcements every 1 s. -->
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <!-- Quick start-up: 5 announcements 100 ms apart before settling on the 1 s period. -->
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <!-- Metatraffic unicast on loopback. Port left out: Fast DDS uses the well-known port of this
               participant's id. Giving a unicast list and NO multicast list means no SPDP multicast locator. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- Discovery by unicast to the participant ids 0..31 on this host (maxInitialPeersRange). -->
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

    <!-- OPT-IN: shared memory only, discovery included (the SHM transport's default metatraffic locators: the
         domain's shared-memory discovery port). No socket at all, and each sample crosses once: with UDP loopback
         beside SHM (the default), Fast DDS 2.9.1 sends every same-host sample over both (docs/dds.md). NOT the
         default: a SIGKILLed and restarted service recovers worse (seconds of lost samples, docs/dds.md). -->
    <participant profile_name="rotamag.participant.shm_only">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rotamag.shm</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- A peer that dies without saying goodbye is dropped after 3 s; announcements every 1 s. -->
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <!-- Quick start-up: 5 announcements 100 ms apart before settling on the 1 s period. -->
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- OPT-IN: several hosts on one lab segment, SPDP multicast on the whitelisted interface only. -->
    <participant profile_name="rotamag.participant.lab">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rotamag.shm</transport_id>
          <transport_id>rotamag.udp.lab</transport_id>
        </userTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <!-- The standard SPDP group and port of domain 0 is 239.255.0.1:7400; the port is left out so Fast DDS
               computes it for the domain in use. -->
          <metatrafficMulticastLocatorList>
            <locator>
              <udpv4>
                <address>239.255.0.1</address>
              </udpv4>
            </locator>
          </metatrafficMulticastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <!-- OPT-IN: discovery server. Server on the lab host 192.168.50.1 (edit):
         fastdds discovery -i 0 -l 192.168.50.1 -p 11811
         The prefix is the one `fastdds discovery -i 0` uses. -->
    <participant profile_name="rotamag.participant.discovery_client">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rotamag.shm</transport_id>
          <transport_id>rotamag.udp.lab</transport_id>
        </userTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>192.168.50.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod>
              <nanosec>250000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- OPT-IN: DDS-Security on this host's default transports (docs/security.md). The rotamag.participant profile plus
         the builtin plugins: PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC encryption.
         The files come from ROTAMAG_SECURITY_DIR (deploy/security/make_lab_ca.sh) and the identity
         ROTAMAG_SECURITY_IDENTITY (default: the service's name); rotamag::dds::Node adds their paths. -->
    <participant profile_name="rotamag.participant.secure">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rotamag.shm</transport_id>
          <transport_id>rotamag.udp.loopback</transport_id>
        </userTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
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
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- ===================================== endpoints =====================================
         Reliable roles: Fast DDS's default heartbeat period (3 s) makes a lost sample wait seconds for repair;
         100 ms heartbeats and 1 ms NACK / heartbeat response delays repair within ~0.1 s on loopback.
         Resource limits: unkeyed topics (one instance); samples sized to the history so large types
         (CameraFrame) never preallocate the Fast DDS default of 100 samples. -->

    <!-- command: reliable, transient-local, keep-last 16, writer lifespan 5 s. Operator commands, goals, drive
         control, their acknowledgements. Transient-local because a volatile command was lost by a reader that the
         writer had matched but that had not yet matched the writer (discovery's last moment): a transient-local
         reader asks for it when it matches. Services drop samples written before they started
         (Node::writtenBeforeStart), so a restarted service never acts on a command from a writer's history; the
         lifespan bounds what a late recorder or echo gets. docs/dds.md "Operator commands". -->
    <data_writer profile_name="rotamag.command.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <lifespan><duration><sec>5</sec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>1000000</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec></nackSupressionDuration>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.command.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>1000000</nanosec></heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- setpoint: reliable, volatile, keep-last 4. Field and magnet setpoints. -->
    <data_writer profile_name="rotamag.setpoint.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>50000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>1000000</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec></nackSupressionDuration>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.setpoint.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>1000000</nanosec></heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- stream: best-effort, volatile, keep-last 1. kHz coil commands, 100 Hz state, poses.
         Data-sharing OFF (the SHM transport carries it on this host): a data-sharing writer that is SIGKILLed while
         it holds its segment's interprocess mutex makes every reader that locks it next throw
         (boost interprocess_exception "owner died without unlocking") and terminate - a dead coil drive took the
         plant with it 1 run in 4 once the drive streamed 121-sample commands (docs/decisions.md "No data-sharing").
         A killed service must never take a peer with it; the copy costs microseconds at these sizes. -->
    <data_writer profile_name="rotamag.stream.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
          <extra_samples>3</extra_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.stream.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- state: reliable, transient-local, keep-last 1 (per writer). Calibration, health, latched status: a reader
         that joins late gets each writer's last sample. The reader keeps 32 so the latched samples of many writers
         (the health of every service) arriving together are all delivered. Data-sharing OFF: low rate, and these
         samples must also be visible to wire tools. -->
    <data_writer profile_name="rotamag.state.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <initialHeartbeatDelay><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><nanosec>1000000</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec></nackSupressionDuration>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.state.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>1000000</nanosec></heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- frame: best-effort, volatile, keep-last 2. Camera frames (up to 1.2 MB). Data-sharing OFF for the reason
         given at `stream`: the SHM transport with its 8 MiB segment carries them (one copy more per frame). -->
    <data_writer profile_name="rotamag.frame.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
          <allocated_samples>2</allocated_samples>
          <extra_samples>2</extra_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.frame.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
          <allocated_samples>2</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ============================ simulated clock (ROTAMAG_CLOCK=sim only) ============================
         The lock-step counts every sample a participant writes and waits until its readers have processed them
         (docs/decisions.md "Simulated clock"), so in simulated time the streams need histories deep enough for a
         burst of one tick: "<role>.lockstep" replaces "<role>" for stream and frame. Best-effort on purpose: the
         lock-step itself repairs a loss (the plant re-sends a tick every 100 ms, a participant answers again, a reader
         short of a sample for 250 ms is re-based and it is counted). Reliable histories here ran into two Fast DDS
         2.9 behaviours: with data-sharing a writer at 200-1000 samples/s ran out of its payload pool within ~65
         samples (write refused, OUT_OF_RESOURCES); without it, a keep-last writer that overwrote unacknowledged
         samples left readers processing ever-longer GAP ranges (seen in gdb), until a 5 ms tick took a second.
         Data-sharing OFF: the SHM transport's copy costs less than the pool's bookkeeping at these rates. -->
    <!-- clock: rotamag/clock/tick and rotamag/clock/ack, reliable, keep-last 256. -->
    <data_writer profile_name="rotamag.clock.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
          <extra_samples>2</extra_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.clock.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- stream in simulated time: reliable, keep-last 256 (a tick may carry several commands). -->
    <data_writer profile_name="rotamag.stream.lockstep.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
          <extra_samples>3</extra_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.stream.lockstep.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- frame in simulated time: reliable, keep-last 4. -->
    <data_writer profile_name="rotamag.frame.lockstep.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
          <extra_samples>2</extra_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rotamag.frame.lockstep.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
