<?xml version="1.0" ?>
<robot name="partnet_dressing_table-01">
	<link name="base"/>
	<link name="link_0">
		<visual name="drawer_front-1">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-1.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_bottom-2">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-2.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_side-3">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-3.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_side-4">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-4.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_back-5">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-5.obj"/>
			</geometry>
		</visual>
		<visual name="handle-6">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-6.obj"/>
			</geometry>
		</visual>
		<visual name="handle-6">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-7.obj"/>
			</geometry>
		</visual>
		<visual name="handle-6">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-8.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-1.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-2.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-3.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-4.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-5.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-6.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-7.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-8.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_0" type="prismatic">
		<origin xyz="0.0 0.0 0.0"/>
		<axis xyz="0.0 0.0 1.0"/>
		<child link="link_0"/>
		<parent link="link_7"/>
		<limit lower="0" upper="0.215"/>
	</joint>
	<link name="link_1">
		<visual name="drawer_front-7">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-9.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_bottom-8">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-10.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_side-9">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-11.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_side-10">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-12.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_back-11">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-13.obj"/>
			</geometry>
		</visual>
		<visual name="handle-12">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-14.obj"/>
			</geometry>
		</visual>
		<visual name="handle-12">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-15.obj"/>
			</geometry>
		</visual>
		<visual name="handle-12">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-16.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-9.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-10.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-11.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-12.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-13.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-14.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-15.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-16.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_1" type="prismatic">
		<origin xyz="0.0 0.0 0.0"/>
		<axis xyz="0.0 0.0 1.0"/>
		<child link="link_1"/>
		<parent link="link_7"/>
		<limit lower="0" upper="0.215"/>
	</joint>
	<link name="link_2">
		<visual name="leg-13">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-17.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-17.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_2" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_2"/>
		<parent link="link_7"/>
	</joint>
	<link name="link_3">
		<visual name="leg-14">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-18.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-18.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_3" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_3"/>
		<parent link="link_7"/>
	</joint>
	<link name="link_4">
		<visual name="leg-15">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-19.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-19.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_4" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_4"/>
		<parent link="link_7"/>
	</joint>
	<link name="link_5">
		<visual name="leg-16">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-20.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-20.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_5" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_5"/>
		<parent link="link_7"/>
	</joint>
	<link name="link_6">
		<visual name="mirror_frame-17">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-21.obj"/>
			</geometry>
		</visual>
		<visual name="mirror_glass-18">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-22.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-21.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-22.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_6" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_6"/>
		<parent link="link_7"/>
	</joint>
	<link name="link_7">
		<visual name="tabletop-19">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-23.obj"/>
			</geometry>
		</visual>
		<visual name="apron-20">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-24.obj"/>
			</geometry>
		</visual>
		<visual name="apron-21">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-25.obj"/>
			</geometry>
		</visual>
		<visual name="apron-22">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-26.obj"/>
			</geometry>
		</visual>
		<visual name="apron-23">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-27.obj"/>
			</geometry>
		</visual>
		<visual name="apron-24">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-28.obj"/>
			</geometry>
		</visual>
		<visual name="apron-25">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-29.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_housing-26">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-30.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_housing-27">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-31.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_housing-28">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-32.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_housing-29">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-33.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_housing-30">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-34.obj"/>
			</geometry>
		</visual>
		<visual name="drawer_housing-31">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-35.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-23.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-24.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-25.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-26.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-27.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-28.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-29.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-30.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-31.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-32.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-33.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-34.obj"/>
			</geometry>
		</collision>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-35.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_7" type="fixed">
		<origin rpy="1.570796326794897 0.0 -1.570796326794897" xyz="0 0 0"/>
		<child link="link_7"/>
		<parent link="base"/>
	</joint>
</robot>
