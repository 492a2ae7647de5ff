<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of one identity: SUBJECT_NAME (its certificate's subject, as
     `openssl x509 -noout -subject -nameopt RFC2253` prints it) may publish and subscribe the
     arm's two topics (rt/robot/...) in DOMAIN_ID; anything else is denied. NOT_BEFORE and
     NOT_AFTER bound its validity (UTC, 2026-01-01T00:00:00). Signed like the governance. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="purkinje_grant">
      <subject_name>SUBJECT_NAME</subject_name>
      <validity>
        <not_before>NOT_BEFORE</not_before>
        <not_after>NOT_AFTER</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id>DOMAIN_ID</id>
        </domains>
        <publish>
          <topics>
            <topic>TOPICS</topic>
            <!-- ROS 2's graph topic (ros2 node list), as SROS2 grants it to every node. -->
            <topic>ros_discovery_info</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>TOPICS</topic>
            <topic>ros_discovery_info</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
