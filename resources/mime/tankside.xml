<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-tankside-mission-log">
    <comment>Tankside mission log</comment>
    <glob pattern="*.mcap"/>
    <glob pattern="*.rblog"/>
  </mime-type>
</mime-info>
