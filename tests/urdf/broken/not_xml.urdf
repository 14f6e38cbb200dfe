<!-- expect: URDF not_xml.urdf: Error reading end tag -->
<robot name="broken"><link name="base"></robot>
