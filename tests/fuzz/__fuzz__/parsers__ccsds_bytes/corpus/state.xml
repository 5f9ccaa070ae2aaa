<?xml version="1.0" encoding="UTF-8"?>
<opm xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="https://sanaregistry.org/r/ndmxml_unqualified/ndmxml-3.0.0-master-3.0.xsd"
     id="CCSDS_OPM_VERS" version="3.0">
  <header>
    <COMMENT>XML form of a GEO OPM</COMMENT>
    <CREATION_DATE>2026-12-01T10:00:00</CREATION_DATE>
    <ORIGINATOR>OPERATOR-X</ORIGINATOR>
  </header>
  <body>
    <segment>
      <metadata>
        <OBJECT_NAME>GEOSAT-1</OBJECT_NAME>
        <OBJECT_ID>2020-001A</OBJECT_ID>
        <CENTER_NAME>EARTH</CENTER_NAME>
        <REF_FRAME>EME2000</REF_FRAME>
        <TIME_SYSTEM>UTC</TIME_SYSTEM>
      </metadata>
      <data>
        <COMMENT>State vector</COMMENT>
        <stateVector>
          <EPOCH>2027-01-01T00:00:00.000</EPOCH>
          <X units="km">42164.137</X>
          <Y units="km">0.0</Y>
          <Z units="km">0.0</Z>
          <X_DOT units="km/s">0.0</X_DOT>
          <Y_DOT units="km/s">3.0746599</Y_DOT>
          <Z_DOT units="km/s">0.0</Z_DOT>
        </stateVector>
        <keplerianElements>
          <SEMI_MAJOR_AXIS units="km">42164.137</SEMI_MAJOR_AXIS>
          <ECCENTRICITY>0.0</ECCENTRICITY>
          <INCLINATION units="deg">0.0</INCLINATION>
          <RA_OF_ASC_NODE units="deg">0.0</RA_OF_ASC_NODE>
          <ARG_OF_PERICENTER units="deg">0.0</ARG_OF_PERICENTER>
          <TRUE_ANOMALY units="deg">0.0</TRUE_ANOMALY>
          <GM units="km**3/s**2">398600.4418</GM>
        </keplerianElements>
        <spacecraftParameters>
          <MASS units="kg">2000.0</MASS>
          <SOLAR_RAD_AREA units="m**2">20.0</SOLAR_RAD_AREA>
          <SOLAR_RAD_COEFF>1.3</SOLAR_RAD_COEFF>
        </spacecraftParameters>
        <maneuverParameters>
          <MAN_EPOCH_IGNITION>2027-01-01T06:00:00.000</MAN_EPOCH_IGNITION>
          <MAN_DURATION units="s">0.0</MAN_DURATION>
          <MAN_DELTA_MASS units="kg">-0.1</MAN_DELTA_MASS>
          <MAN_REF_FRAME>RTN</MAN_REF_FRAME>
          <MAN_DV_1 units="km/s">0.0</MAN_DV_1>
          <MAN_DV_2 units="km/s">0.0012</MAN_DV_2>
          <MAN_DV_3 units="km/s">0.0</MAN_DV_3>
        </maneuverParameters>
        <userDefinedParameters>
          <USER_DEFINED parameter="OPERATOR">Shift A</USER_DEFINED>
        </userDefinedParameters>
      </data>
    </segment>
  </body>
</opm>
