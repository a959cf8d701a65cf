<?xml version="1.0" encoding="UTF-8" ?>
<!--
  neurodmc QoS profiles (Fast DDS 2.9 XML). Loaded explicitly by neurodmc::dds::LoadQosProfiles
  (FASTDDS_DEFAULT_PROFILES_FILE is not honoured in 2.9). The file is found by
  neurodmc::dds::FindQosProfileFile: an explicit path, else $NEURODMC_QOS_FILE, else the copy
  next to the binary or in ../idl/ from it (build/idl/neurodmc_qos.xml), else the compiled-in
  build-tree copy and then this source file.

  The profile names are constants in idl/qos.h; change both together. Another DDS vendor
  cannot load this file: idl/README.md ("QoS") gives the same values as a vendor-neutral
  table, and plant/cyclone/cyclone_qos.cc sets them with the Cyclone C API.

  Classes of traffic (the writer and the reader profile of a class have the same values,
  but for the liveliness lease, which only writers set):
    class          topics                                     reliability durability       history
    control path   Measurement, Disturbance, ControlAction    RELIABLE    VOLATILE         KEEP_LAST 1024
    status         ControllerStatus                           RELIABLE    VOLATILE         KEEP_LAST 1024
    set point      SetPoint                                   RELIABLE    TRANSIENT_LOCAL  KEEP_LAST 1
    command        OperatorCommand                            RELIABLE    VOLATILE         KEEP_LAST 16

  Silent peers: no endpoint sets a DEADLINE (infinite, the DDS default). Every writer
  offers AUTOMATIC LIVELINESS with a 2 s lease, asserted every 0.5 s; the READERS request an
  infinite lease. A requested deadline or finite lease makes Fast DDS 2.9 reschedule a timer
  on every sample received, and an offered deadline makes it look through every instance
  of the writer on every write (idl/README.md, "Why no endpoint sets a deadline"). The
  controller watches for a silent plant itself, on its main thread
  (controller/app/silence_watch.h), a plant times out each answer itself, and a peer whose
  process died is dropped with its participant after the 4 s discovery lease. OWNERSHIP is
  not set (SHARED).

  Compatibility rules when overriding in code (TypedWriter/TypedReader options) or when
  matching these profiles from another vendor: a writer may offer a SHORTER deadline than
  its readers request, never a longer one, or they do not match (Fast DDS then reports an
  incompatible QoS on both sides, and no sample flows). The same holds for the liveliness
  lease. Our readers request neither, so every writer matches them on these two; our
  writers offer no deadline, so a reader of yours must request none, and a 2 s lease, so it
  may request 2 s or longer, or none. RELIABLE readers need
  RELIABLE writers; TRANSIENT_LOCAL readers need TRANSIENT_LOCAL writers: a VOLATILE writer
  fails the set point reader.

  History: the control path and the status keep 1024 samples per loop, so a reader that
  falls behind for a moment (a monitor writing SQLite on a loaded machine) is caught up by
  the reliable protocol instead of losing the samples that a short KEEP_LAST overwrote.

  Resource limits: up to 1024 loops (instances) per endpoint. Every reader of a topic sees
  every loop of the domain (a plant's ControlAction reader too), so the limit is per domain,
  not per process. The depth and max_samples_per_instance are per instance (per loop_id),
  max_samples is per endpoint: control path and status 1048576 / 1024 / 1024, set point
  1024 / 1024 / 1, command 16384 / 1024 / 16
  (max_samples / max_instances / max_samples_per_instance). Limits are caps, not
  allocations: the history grows with the loops that exist. Fast DDS requires
  max_samples >= max_instances * max_samples_per_instance and depth <= max_samples_per_instance.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>neurodmc_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>neurodmc_shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Every process: shared memory between processes on one host, UDPv4 otherwise
         (Fast DDS's default transports), intra-process delivery inside one process. The
         shared-memory segment is 2 MiB and its port queue 4096 messages instead of the
         defaults' 512 KiB and 512: a controller of 1000 loops sampled together receives
         2000 messages in a burst, which overflowed them, and the samples lost waited a
         second for the reliable protocol's repair (neurodmc-bench-scale: p99 1.1 s, 0.1 s
         now). -->
    <participant profile_name="neurodmc_participant">
      <rtps>
        <name>neurodmc</name>
        <builtin>
          <!-- A participant that dies without saying so (kill -9) is dropped after 4 s
               instead of Fast DDS's default 20 s, so a restarted peer takes its place. -->
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>neurodmc_shm</transport_id>
          <transport_id>neurodmc_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- UDPv4 only: no shared-memory segments, so a process killed with -9 leaves nothing
         in /dev/shm. For tests that kill processes, and for transport comparisons. -->
    <participant profile_name="neurodmc_participant_udp">
      <rtps>
        <name>neurodmc</name>
        <builtin>
          <!-- A participant that dies without saying so (kill -9) is dropped after 4 s
               instead of Fast DDS's default 20 s, so a restarted peer takes its place. -->
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>neurodmc_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Control path: Measurement, Disturbance, ControlAction. -->
    <data_writer profile_name="neurodmc_control_path_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1048576</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="neurodmc_control_path_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1048576</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ControllerStatus: like the control path, with room for a slower monitor. -->
    <data_writer profile_name="neurodmc_status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1048576</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="neurodmc_status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1024</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1048576</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- SetPoint: a late joiner gets the latest value of every loop. No deadline: set points
         change rarely. -->
    <data_writer profile_name="neurodmc_set_point_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- A reliable reader acknowledges on a heartbeat: with Fast DDS's 3 s default a
           writer that waits for the acknowledgment of a set point or a command (a
           lockstep plant at each set-point change, the monitor's web page) waited 3 s. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="neurodmc_set_point_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- OperatorCommand: every command is delivered to the controllers present; a controller
         started later does not replay old commands (VOLATILE). A short-lived sender should
         WaitForMatch before writing and WaitForAcknowledgments before exiting. -->
    <data_writer profile_name="neurodmc_command_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>500000000</nanosec>
          </announcement_period>
        </liveliness>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- A reliable reader acknowledges on a heartbeat: with Fast DDS's 3 s default a
           writer that waits for the acknowledgment of a set point or a command (a
           lockstep plant at each set-point change, the monitor's web page) waited 3 s. -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="neurodmc_command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
