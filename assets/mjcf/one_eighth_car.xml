<!-- The 1/8 car (Jazar & Marzbani 2024, ch. 8): a mass on a spring and damper whose base follows the road.
     Topology only: vv_mujoco.build_model writes m, k and c from vv_mujoco.OneEighthCar. -->
<mujoco model="one_eighth_car">
  <include file="common/defaults.xml"/>
  <worldbody>
    <!-- Side view fixed to the road frame (the car does not translate): body heave, pitch and the road pass
         through it. vv_mujoco.build_model sets its height from the body's. -->
    <camera name="side" mode="fixed" pos="0 -2.2 0.25" xyaxes="1 0 0 0 0 1"/>
    <body name="body" pos="0 0 0.5">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="body" type="box" size="0.25 0.25 0.1" material="body"/>
      <site name="cg"/>
    </body>
  </worldbody>
  <actuator>
    <general name="tire" class="road_element" joint="heave"/>
    <general name="active" class="active" joint="heave"/>
  </actuator>
  <sensor>
    <framelinacc name="body_accel" objtype="site" objname="cg"/>
    <actuatorfrc name="tire_force" actuator="tire"/>
    <actuatorfrc name="active_force" actuator="active"/>
  </sensor>
</mujoco>
