<robot e="ho" name="14"><link name="iiwa_link_0">
f_o</link>
  <joint name="" type="revolute">
 <parent link="iiwa_link_0"/>
   nk<child link="iiwa_link_0"/>
   <limit effort="9" velocity="2.3561"/>amin</joint>0
</robot>
