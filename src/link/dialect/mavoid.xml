<?xml version="1.0"?>
<!-- mavoid's MAVLink dialect: what only mavoid has (the laser's stored points, the reactive
     planner's decisions and the triangle sides it weighed, a pop-up put into the simulated world).
     It extends common.xml; a tool that does not know it drops these messages and refuses the
     command, which is harmless: the cockpit sends them only to a vehicle that announces the
     dialect (MAVOID_VEHICLE after its HEARTBEAT).
     Message ids 52500-52599 and command ids 52500-52599: no dialect in the MAVLink repository's
     all.xml uses them. src/link/mavoid/link/mavoid_messages.hpp holds the same definitions in
     wire order; src/link/node/crosscheck.mjs checks the two agree. -->
<mavlink>
  <include>common.xml</include>
  <version>1</version>
  <dialect>0</dialect>
  <enums>
    <enum name="MAVOID_DECISION_KIND">
      <description>What a reactive decision did (the event log's "decision" kinds).</description>
      <entry value="0" name="MAVOID_DECISION_AVOID"><description>An obstacle on the path: a triangle side chosen, avoidance begins.</description></entry>
      <entry value="1" name="MAVOID_DECISION_SWITCH"><description>While avoiding, another side chosen.</description></entry>
      <entry value="2" name="MAVOID_DECISION_RESUME"><description>The obstacles are behind: back to the mission.</description></entry>
      <entry value="3" name="MAVOID_DECISION_UNTRACKABLE"><description>Avoidance begins on a side that cannot be tracked in time.</description></entry>
      <entry value="4" name="MAVOID_DECISION_BLOCKED"><description>No side could be flown.</description></entry>
      <entry value="5" name="MAVOID_DECISION_REPLAN"><description>A new path planned round the obstacles found, flown instead.</description></entry>
      <entry value="6" name="MAVOID_DECISION_ESCAPE"><description>The last resort: the longest free way, or an orbit over clear ground.</description></entry>
      <entry value="7" name="MAVOID_DECISION_CLIMB"><description>The last resort: a climb over the map's buildings onto a side clear of them.</description></entry>
    </enum>
    <enum name="MAVOID_SIDE_FLAGS" bitmask="true">
      <description>What became of a triangle side in the decision that weighed it (paper section IV).</description>
      <entry value="1" name="MAVOID_SIDE_CROSSED"><description>Removed in step 4: it crosses another point's triangle.</description></entry>
      <entry value="2" name="MAVOID_SIDE_TRACKABLE"><description>Survived step 5: it can be tracked in time.</description></entry>
      <entry value="4" name="MAVOID_SIDE_CASE_ONE"><description>Its track point comes from the turn circle (case 1), else from the projection (case 2).</description></entry>
      <entry value="8" name="MAVOID_SIDE_CHOSEN"><description>The side the decision flies.</description></entry>
    </enum>
    <enum name="MAV_CMD">
      <entry value="52500" name="MAV_CMD_MAVOID_ADD_POPUP" hasLocation="false" isDestination="false">
        <description>Simulator only: put a box-shaped pop-up obstacle, in no map, into the simulated world. Refused (MAV_RESULT_UNSUPPORTED) by a real vehicle.</description>
        <param index="1" label="North" units="m">North of the local origin, centre of the box.</param>
        <param index="2" label="East" units="m">East of the local origin, centre of the box.</param>
        <param index="3" label="Width north" units="m" minValue="1">Extent along north.</param>
        <param index="4" label="Width east" units="m" minValue="1">Extent along east.</param>
        <param index="5" label="Height" units="m" minValue="1">Height above the ground.</param>
        <param index="6" reserved="true" default="0"/>
        <param index="7" reserved="true" default="0"/>
      </entry>
    </enum>
  </enums>
  <messages>
    <message id="52500" name="MAVOID_VEHICLE">
      <description>Sent after HEARTBEAT by a vehicle that speaks this dialect; the cockpit sends the dialect's commands only to one that does.</description>
      <field type="uint8_t" name="dialect_version">This dialect's version.</field>
      <field type="uint8_t" name="simulated">1 for mavoid's simulator, where MAV_CMD_MAVOID_ADD_POPUP works.</field>
      <field type="double" name="origin_lat" units="deg">The local NED origin's latitude (WGS-84).</field>
      <field type="double" name="origin_lon" units="deg">The local NED origin's longitude.</field>
      <field type="float" name="origin_alt" units="m">The local origin's altitude (AMSL).</field>
      <field type="float" name="laser_range" units="m">The laser ranger's reach.</field>
    </message>
    <message id="52501" name="MAVOID_LASER_POINT">
      <description>An obstacle point the laser found and the aircraft stored (paper section III), in the local NED frame.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="float" name="x" units="m">North.</field>
      <field type="float" name="y" units="m">East.</field>
      <field type="float" name="z" units="m">Down.</field>
      <field type="uint16_t" name="stored">Points in the memory after this one.</field>
    </message>
    <message id="52502" name="MAVOID_DECISION">
      <description>A reactive decision (paper section IV): what it did, from where, and how many triangle sides it weighed (each follows as MAVOID_SIDE with the same decision number).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint32_t" name="decision">The decision's number, from 1.</field>
      <field type="float" name="x" units="m">The aircraft's north.</field>
      <field type="float" name="y" units="m">The aircraft's east.</field>
      <field type="float" name="course" units="rad">The aircraft's course.</field>
      <field type="float" name="desired_course" units="rad">Step 1's course, psi_d.</field>
      <field type="uint16_t" name="points_considered">Obstacle points kept by step 2.</field>
      <field type="uint16_t" name="sides">Triangle sides weighed (MAVOID_SIDE messages that follow).</field>
      <field type="uint16_t" name="chosen">Index of the side flown, 65535 for none.</field>
      <field type="uint8_t" name="kind" enum="MAVOID_DECISION_KIND">What the decision did.</field>
      <field type="uint8_t" name="side_map_clear">1 when the side flown keeps the clearance from the map's buildings.</field>
    </message>
    <message id="52503" name="MAVOID_SIDE">
      <description>One triangle side weighed by a decision: from its apex to the base corner beside its point, and the track point r the aircraft would fly to.</description>
      <field type="uint32_t" name="decision">The MAVOID_DECISION this side belongs to.</field>
      <field type="float" name="apex_x" units="m">Apex, north.</field>
      <field type="float" name="apex_y" units="m">Apex, east.</field>
      <field type="float" name="end_x" units="m">Base corner, north.</field>
      <field type="float" name="end_y" units="m">Base corner, east.</field>
      <field type="float" name="track_x" units="m">Track point r, north.</field>
      <field type="float" name="track_y" units="m">Track point r, east.</field>
      <field type="float" name="cost" units="m">Distance from the aircraft to r.</field>
      <field type="uint16_t" name="index">Index among the decision's sides.</field>
      <field type="int8_t" name="side">-1 left of psi_d, +1 right.</field>
      <field type="uint8_t" name="flags" enum="MAVOID_SIDE_FLAGS" display="bitmask">What became of it.</field>
    </message>
  </messages>
</mavlink>
