<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later -->
<!-- shared-mime-info entries for the motion-capture files TrajFill opens (installed to
     share/mime/packages/trajfill.xml). Formats: docs/formats.md of the C3D and TRC readers. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-c3d">
    <comment>C3D motion-capture data</comment>
    <acronym>C3D</acronym>
    <expanded-acronym>Coordinate 3D</expanded-acronym>
    <generic-icon name="application-x-generic"/>
    <!-- The 512-byte header starts with the parameter section's block number (2 in nearly every
         file; 7 and 11 occur) and the key byte 0x50. -->
    <magic priority="60">
      <match type="big16" offset="0" value="0x0050" mask="0xE0FF"/>
    </magic>
    <glob pattern="*.c3d"/>
  </mime-type>
  <mime-type type="text/x-trc">
    <comment>TRC marker trajectories</comment>
    <acronym>TRC</acronym>
    <expanded-acronym>Track Row Column</expanded-acronym>
    <sub-class-of type="text/plain"/>
    <generic-icon name="text-x-generic"/>
    <!-- Every TRC (Motion Analysis, OpenSim, BTK) starts with "PathFileType". -->
    <magic priority="60">
      <match type="string" offset="0" value="PathFileType"/>
    </magic>
    <glob pattern="*.trc"/>
  </mime-type>
</mime-info>
