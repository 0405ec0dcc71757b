# dds
