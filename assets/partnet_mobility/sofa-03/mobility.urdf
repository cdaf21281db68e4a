<?xml version="1.0" ?>
<robot name="partnet_sofa-03">
	<link name="base"/>
	<link name="link_0">
		<visual name="back-1">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-1.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-1.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_0" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_0"/>
		<parent link="link_4"/>
	</joint>
	<link name="link_1">
		<visual name="arm-2">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-2.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-2.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_1" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_1"/>
		<parent link="link_4"/>
	</joint>
	<link name="link_2">
		<visual name="arm-3">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-3.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-3.obj"/>
			</geometry>
		</collision>
	</link>
	<joint name="joint_2" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_2"/>
		<parent link="link_4"/>
	</joint>
	<link name="link_3">
		<visual name="leg-4">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-4.obj"/>
			</geometry>
		</visual>
		<visual name="leg-5">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-5.obj"/>
			</geometry>
		</visual>
		<visual name="leg-6">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-6.obj"/>
			</geometry>
		</visual>
		<visual name="leg-7">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-7.obj"/>
			</geometry>
		</visual>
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
	</link>
	<joint name="joint_3" type="fixed">
		<origin xyz="0.0 0.0 0.0"/>
		<child link="link_3"/>
		<parent link="link_4"/>
	</joint>
	<link name="link_4">
		<visual name="seat_base-8">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-8.obj"/>
			</geometry>
		</visual>
		<visual name="seat_cushion-9">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-9.obj"/>
			</geometry>
		</visual>
		<visual name="seat_cushion-10">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-10.obj"/>
			</geometry>
		</visual>
		<visual name="seat_cushion-11">
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-11.obj"/>
			</geometry>
		</visual>
		<collision>
			<origin xyz="0.0 0.0 0.0"/>
			<geometry>
				<mesh filename="textured_objs/original-8.obj"/>
			</geometry>
		</collision>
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
	</link>
	<joint name="joint_4" type="fixed">
		<origin rpy="1.570796326794897 0.0 -1.570796326794897" xyz="0 0 0"/>
		<child link="link_4"/>
		<parent link="base"/>
	</joint>
</robot>
