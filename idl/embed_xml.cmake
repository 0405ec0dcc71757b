# Writes INPUT (a text file) into OUTPUT as a C++ raw string constant.
file(READ ${INPUT} CONTENT)
file(WRITE ${OUTPUT}
  "// Generated from idl/qos_profiles.xml at build time; do not edit.\n"
  "#include \"swarm_msgs/topics.hpp\"\n"
  "namespace swarm::msg {\n"
  "const char* const kQosProfilesXml = R\"swarm_xml(${CONTENT})swarm_xml\";\n"
  "}\n")
