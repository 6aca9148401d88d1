<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-21T20:41:08.768221+00:00 by Eclipse SUMO netgenerate 1.28.0
<netgenerateConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netgenerateConfiguration.xsd">

    <grid_network>
        <grid value="true"/>
        <grid.length value="200.0"/>
        <grid.x-number value="4"/>
        <grid.y-number value="4"/>
        <grid.x-attach-length value="200.0"/>
        <grid.y-attach-length value="200.0"/>
    </grid_network>

    <output>
        <output-file value="/work/main/src/tdlab/envs/traffic/data/grid4x4.net.xml"/>
    </output>

    <processing>
        <turn-lanes value="1"/>
        <turn-lanes.length value="400.0"/>
    </processing>

    <building_defaults>
        <default.lanenumber value="2"/>
        <default.speed value="13.89"/>
        <default.junctions.type value="traffic_light"/>
    </building_defaults>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netgenerateConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,1000.00,1000.00" origBoundary="0.00,0.00,1000.00,1000.00" projParameter="!"/>

    <edge id=":A0_0" function="internal">
        <lane id=":A0_0_0" index="0" speed="7.33" length="11.73" shape="192.00,213.60 191.65,209.75 190.60,207.00 188.85,205.35 186.40,204.80"/>
    </edge>
    <edge id=":A0_1" function="internal">
        <lane id=":A0_1_0" index="0" speed="13.89" length="27.43" shape="192.00,213.60 192.50,204.98 193.60,198.61 194.70,192.94 195.20,186.40"/>
        <lane id=":A0_1_1" index="1" speed="13.89" length="27.43" shape="195.20,213.60 195.70,204.98 196.80,198.61 197.90,192.94 198.40,186.40"/>
    </edge>
    <edge id=":A0_3" function="internal">
        <lane id=":A0_3_0" index="0" speed="10.36" length="5.01" shape="198.40,213.60 199.11,208.64"/>
    </edge>
    <edge id=":A0_18" function="internal">
        <lane id=":A0_18_0" index="0" speed="10.36" length="19.50" shape="199.11,208.64 199.35,206.95 202.20,202.20 206.95,199.35 213.60,198.40"/>
    </edge>
    <edge id=":A0_4" function="internal">
        <lane id=":A0_4_0" index="0" speed="6.51" length="9.03" shape="213.60,208.00 211.15,208.35 209.40,209.40 208.35,211.15 208.00,213.60"/>
    </edge>
    <edge id=":A0_5" function="internal">
        <lane id=":A0_5_0" index="0" speed="13.89" length="27.43" shape="213.60,208.00 204.98,207.50 198.61,206.40 192.94,205.30 186.40,204.80"/>
        <lane id=":A0_5_1" index="1" speed="13.89" length="27.43" shape="213.60,204.80 204.98,204.30 198.61,203.20 192.94,202.10 186.40,201.60"/>
    </edge>
    <edge id=":A0_7" function="internal">
        <lane id=":A0_7_0" index="0" speed="10.36" length="5.01" shape="213.60,201.60 208.64,200.89"/>
    </edge>
    <edge id=":A0_19" function="internal">
        <lane id=":A0_19_0" index="0" speed="10.36" length="19.50" shape="208.64,200.89 206.95,200.65 202.20,197.80 199.35,193.05 198.40,186.40"/>
    </edge>
    <edge id=":A0_8" function="internal">
        <lane id=":A0_8_0" index="0" speed="6.51" length="9.03" shape="208.00,186.40 208.35,188.85 209.40,190.60 211.15,191.65 213.60,192.00"/>
    </edge>
    <edge id=":A0_9" function="internal">
        <lane id=":A0_9_0" index="0" speed="13.89" length="27.20" shape="208.00,186.40 208.00,213.60"/>
        <lane id=":A0_9_1" index="1" speed="13.89" length="27.20" shape="204.80,186.40 204.80,213.60"/>
        <lane id=":A0_9_2" index="2" speed="13.89" length="27.20" shape="201.60,186.40 201.60,213.60"/>
    </edge>
    <edge id=":A0_12" function="internal">
        <lane id=":A0_12_0" index="0" speed="10.36" length="7.16" shape="201.60,186.40 200.65,193.05 200.42,193.43"/>
    </edge>
    <edge id=":A0_20" function="internal">
        <lane id=":A0_20_0" index="0" speed="10.36" length="17.36" shape="200.42,193.43 197.80,197.80 193.05,200.65 186.40,201.60"/>
    </edge>
    <edge id=":A0_13" function="internal">
        <lane id=":A0_13_0" index="0" speed="7.33" length="11.73" shape="186.40,192.00 190.25,191.65 193.00,190.60 194.65,188.85 195.20,186.40"/>
    </edge>
    <edge id=":A0_14" function="internal">
        <lane id=":A0_14_0" index="0" speed="13.89" length="27.20" shape="186.40,192.00 213.60,192.00"/>
        <lane id=":A0_14_1" index="1" speed="13.89" length="27.20" shape="186.40,195.20 213.60,195.20"/>
        <lane id=":A0_14_2" index="2" speed="13.89" length="27.20" shape="186.40,198.40 213.60,198.40"/>
    </edge>
    <edge id=":A0_17" function="internal">
        <lane id=":A0_17_0" index="0" speed="10.36" length="7.16" shape="186.40,198.40 193.05,199.35 193.43,199.58"/>
    </edge>
    <edge id=":A0_21" function="internal">
        <lane id=":A0_21_0" index="0" speed="10.36" length="17.36" shape="193.43,199.58 197.80,202.20 200.65,206.95 201.60,213.60"/>
    </edge>
    <edge id=":A1_0" function="internal">
        <lane id=":A1_0_0" index="0" speed="7.33" length="11.73" shape="192.00,413.60 191.65,409.75 190.60,407.00 188.85,405.35 186.40,404.80"/>
    </edge>
    <edge id=":A1_1" function="internal">
        <lane id=":A1_1_0" index="0" speed="13.89" length="27.20" shape="192.00,413.60 192.00,386.40"/>
        <lane id=":A1_1_1" index="1" speed="13.89" length="27.20" shape="195.20,413.60 195.20,386.40"/>
        <lane id=":A1_1_2" index="2" speed="13.89" length="27.20" shape="198.40,413.60 198.40,386.40"/>
    </edge>
    <edge id=":A1_4" function="internal">
        <lane id=":A1_4_0" index="0" speed="10.36" length="5.01" shape="198.40,413.60 199.11,408.64"/>
    </edge>
    <edge id=":A1_19" function="internal">
        <lane id=":A1_19_0" index="0" speed="10.36" length="19.50" shape="199.11,408.64 199.35,406.95 202.20,402.20 206.95,399.35 213.60,398.40"/>
    </edge>
    <edge id=":A1_5" function="internal">
        <lane id=":A1_5_0" index="0" speed="6.51" length="9.03" shape="213.60,408.00 211.15,408.35 209.40,409.40 208.35,411.15 208.00,413.60"/>
    </edge>
    <edge id=":A1_6" function="internal">
        <lane id=":A1_6_0" index="0" speed="13.89" length="27.43" shape="213.60,408.00 204.98,407.50 198.61,406.40 192.94,405.30 186.40,404.80"/>
        <lane id=":A1_6_1" index="1" speed="13.89" length="27.43" shape="213.60,404.80 204.98,404.30 198.61,403.20 192.94,402.10 186.40,401.60"/>
    </edge>
    <edge id=":A1_8" function="internal">
        <lane id=":A1_8_0" index="0" speed="10.36" length="5.01" shape="213.60,401.60 208.64,400.89"/>
    </edge>
    <edge id=":A1_20" function="internal">
        <lane id=":A1_20_0" index="0" speed="10.36" length="19.50" shape="208.64,400.89 206.95,400.65 202.20,397.80 199.35,393.05 198.40,386.40"/>
    </edge>
    <edge id=":A1_9" function="internal">
        <lane id=":A1_9_0" index="0" speed="6.51" length="9.03" shape="208.00,386.40 208.35,388.85 209.40,390.60 211.15,391.65 213.60,392.00"/>
    </edge>
    <edge id=":A1_10" function="internal">
        <lane id=":A1_10_0" index="0" speed="13.89" length="27.20" shape="208.00,386.40 208.00,413.60"/>
        <lane id=":A1_10_1" index="1" speed="13.89" length="27.20" shape="204.80,386.40 204.80,413.60"/>
        <lane id=":A1_10_2" index="2" speed="13.89" length="27.20" shape="201.60,386.40 201.60,413.60"/>
    </edge>
    <edge id=":A1_13" function="internal">
        <lane id=":A1_13_0" index="0" speed="10.36" length="5.01" shape="201.60,386.40 200.89,391.36"/>
    </edge>
    <edge id=":A1_21" function="internal">
        <lane id=":A1_21_0" index="0" speed="10.36" length="19.50" shape="200.89,391.36 200.65,393.05 197.80,397.80 193.05,400.65 186.40,401.60"/>
    </edge>
    <edge id=":A1_14" function="internal">
        <lane id=":A1_14_0" index="0" speed="6.51" length="9.03" shape="186.40,392.00 188.85,391.65 190.60,390.60 191.65,388.85 192.00,386.40"/>
    </edge>
    <edge id=":A1_15" function="internal">
        <lane id=":A1_15_0" index="0" speed="13.89" length="27.20" shape="186.40,392.00 213.60,392.00"/>
        <lane id=":A1_15_1" index="1" speed="13.89" length="27.20" shape="186.40,395.20 213.60,395.20"/>
        <lane id=":A1_15_2" index="2" speed="13.89" length="27.20" shape="186.40,398.40 213.60,398.40"/>
    </edge>
    <edge id=":A1_18" function="internal">
        <lane id=":A1_18_0" index="0" speed="10.36" length="7.16" shape="186.40,398.40 193.05,399.35 193.43,399.58"/>
    </edge>
    <edge id=":A1_22" function="internal">
        <lane id=":A1_22_0" index="0" speed="10.36" length="17.36" shape="193.43,399.58 197.80,402.20 200.65,406.95 201.60,413.60"/>
    </edge>
    <edge id=":A2_0" function="internal">
        <lane id=":A2_0_0" index="0" speed="7.33" length="11.73" shape="192.00,613.60 191.65,609.75 190.60,607.00 188.85,605.35 186.40,604.80"/>
    </edge>
    <edge id=":A2_1" function="internal">
        <lane id=":A2_1_0" index="0" speed="13.89" length="27.20" shape="192.00,613.60 192.00,586.40"/>
        <lane id=":A2_1_1" index="1" speed="13.89" length="27.20" shape="195.20,613.60 195.20,586.40"/>
        <lane id=":A2_1_2" index="2" speed="13.89" length="27.20" shape="198.40,613.60 198.40,586.40"/>
    </edge>
    <edge id=":A2_4" function="internal">
        <lane id=":A2_4_0" index="0" speed="10.36" length="5.01" shape="198.40,613.60 199.11,608.64"/>
    </edge>
    <edge id=":A2_19" function="internal">
        <lane id=":A2_19_0" index="0" speed="10.36" length="19.50" shape="199.11,608.64 199.35,606.95 202.20,602.20 206.95,599.35 213.60,598.40"/>
    </edge>
    <edge id=":A2_5" function="internal">
        <lane id=":A2_5_0" index="0" speed="6.51" length="9.03" shape="213.60,608.00 211.15,608.35 209.40,609.40 208.35,611.15 208.00,613.60"/>
    </edge>
    <edge id=":A2_6" function="internal">
        <lane id=":A2_6_0" index="0" speed="13.89" length="27.43" shape="213.60,608.00 204.98,607.50 198.61,606.40 192.94,605.30 186.40,604.80"/>
        <lane id=":A2_6_1" index="1" speed="13.89" length="27.43" shape="213.60,604.80 204.98,604.30 198.61,603.20 192.94,602.10 186.40,601.60"/>
    </edge>
    <edge id=":A2_8" function="internal">
        <lane id=":A2_8_0" index="0" speed="10.36" length="5.01" shape="213.60,601.60 208.64,600.89"/>
    </edge>
    <edge id=":A2_20" function="internal">
        <lane id=":A2_20_0" index="0" speed="10.36" length="19.50" shape="208.64,600.89 206.95,600.65 202.20,597.80 199.35,593.05 198.40,586.40"/>
    </edge>
    <edge id=":A2_9" function="internal">
        <lane id=":A2_9_0" index="0" speed="6.51" length="9.03" shape="208.00,586.40 208.35,588.85 209.40,590.60 211.15,591.65 213.60,592.00"/>
    </edge>
    <edge id=":A2_10" function="internal">
        <lane id=":A2_10_0" index="0" speed="13.89" length="27.20" shape="208.00,586.40 208.00,613.60"/>
        <lane id=":A2_10_1" index="1" speed="13.89" length="27.20" shape="204.80,586.40 204.80,613.60"/>
        <lane id=":A2_10_2" index="2" speed="13.89" length="27.20" shape="201.60,586.40 201.60,613.60"/>
    </edge>
    <edge id=":A2_13" function="internal">
        <lane id=":A2_13_0" index="0" speed="10.36" length="5.01" shape="201.60,586.40 200.89,591.36"/>
    </edge>
    <edge id=":A2_21" function="internal">
        <lane id=":A2_21_0" index="0" speed="10.36" length="19.50" shape="200.89,591.36 200.65,593.05 197.80,597.80 193.05,600.65 186.40,601.60"/>
    </edge>
    <edge id=":A2_14" function="internal">
        <lane id=":A2_14_0" index="0" speed="6.51" length="9.03" shape="186.40,592.00 188.85,591.65 190.60,590.60 191.65,588.85 192.00,586.40"/>
    </edge>
    <edge id=":A2_15" function="internal">
        <lane id=":A2_15_0" index="0" speed="13.89" length="27.20" shape="186.40,592.00 213.60,592.00"/>
        <lane id=":A2_15_1" index="1" speed="13.89" length="27.20" shape="186.40,595.20 213.60,595.20"/>
        <lane id=":A2_15_2" index="2" speed="13.89" length="27.20" shape="186.40,598.40 213.60,598.40"/>
    </edge>
    <edge id=":A2_18" function="internal">
        <lane id=":A2_18_0" index="0" speed="10.36" length="7.16" shape="186.40,598.40 193.05,599.35 193.43,599.58"/>
    </edge>
    <edge id=":A2_22" function="internal">
        <lane id=":A2_22_0" index="0" speed="10.36" length="17.36" shape="193.43,599.58 197.80,602.20 200.65,606.95 201.60,613.60"/>
    </edge>
    <edge id=":A3_0" function="internal">
        <lane id=":A3_0_0" index="0" speed="7.33" length="11.73" shape="192.00,813.60 191.65,809.75 190.60,807.00 188.85,805.35 186.40,804.80"/>
    </edge>
    <edge id=":A3_1" function="internal">
        <lane id=":A3_1_0" index="0" speed="13.89" length="27.20" shape="192.00,813.60 192.00,786.40"/>
        <lane id=":A3_1_1" index="1" speed="13.89" length="27.20" shape="195.20,813.60 195.20,786.40"/>
        <lane id=":A3_1_2" index="2" speed="13.89" length="27.20" shape="198.40,813.60 198.40,786.40"/>
    </edge>
    <edge id=":A3_4" function="internal">
        <lane id=":A3_4_0" index="0" speed="10.36" length="7.16" shape="198.40,813.60 199.35,806.95 199.58,806.57"/>
    </edge>
    <edge id=":A3_18" function="internal">
        <lane id=":A3_18_0" index="0" speed="10.36" length="17.36" shape="199.58,806.57 202.20,802.20 206.95,799.35 213.60,798.40"/>
    </edge>
    <edge id=":A3_5" function="internal">
        <lane id=":A3_5_0" index="0" speed="7.33" length="11.73" shape="213.60,808.00 209.75,808.35 207.00,809.40 205.35,811.15 204.80,813.60"/>
    </edge>
    <edge id=":A3_6" function="internal">
        <lane id=":A3_6_0" index="0" speed="13.89" length="27.43" shape="213.60,808.00 204.98,807.50 198.61,806.40 192.94,805.30 186.40,804.80"/>
        <lane id=":A3_6_1" index="1" speed="13.89" length="27.43" shape="213.60,804.80 204.98,804.30 198.61,803.20 192.94,802.10 186.40,801.60"/>
    </edge>
    <edge id=":A3_8" function="internal">
        <lane id=":A3_8_0" index="0" speed="10.36" length="5.01" shape="213.60,801.60 208.64,800.89"/>
    </edge>
    <edge id=":A3_19" function="internal">
        <lane id=":A3_19_0" index="0" speed="10.36" length="19.50" shape="208.64,800.89 206.95,800.65 202.20,797.80 199.35,793.05 198.40,786.40"/>
    </edge>
    <edge id=":A3_9" function="internal">
        <lane id=":A3_9_0" index="0" speed="6.51" length="9.03" shape="208.00,786.40 208.35,788.85 209.40,790.60 211.15,791.65 213.60,792.00"/>
    </edge>
    <edge id=":A3_10" function="internal">
        <lane id=":A3_10_0" index="0" speed="13.89" length="27.43" shape="208.00,786.40 207.50,795.02 206.40,801.39 205.30,807.06 204.80,813.60"/>
        <lane id=":A3_10_1" index="1" speed="13.89" length="27.43" shape="204.80,786.40 204.30,795.02 203.20,801.39 202.10,807.06 201.60,813.60"/>
    </edge>
    <edge id=":A3_12" function="internal">
        <lane id=":A3_12_0" index="0" speed="10.36" length="5.01" shape="201.60,786.40 200.89,791.36"/>
    </edge>
    <edge id=":A3_20" function="internal">
        <lane id=":A3_20_0" index="0" speed="10.36" length="19.50" shape="200.89,791.36 200.65,793.05 197.80,797.80 193.05,800.65 186.40,801.60"/>
    </edge>
    <edge id=":A3_13" function="internal">
        <lane id=":A3_13_0" index="0" speed="6.51" length="9.03" shape="186.40,792.00 188.85,791.65 190.60,790.60 191.65,788.85 192.00,786.40"/>
    </edge>
    <edge id=":A3_14" function="internal">
        <lane id=":A3_14_0" index="0" speed="13.89" length="27.20" shape="186.40,792.00 213.60,792.00"/>
        <lane id=":A3_14_1" index="1" speed="13.89" length="27.20" shape="186.40,795.20 213.60,795.20"/>
        <lane id=":A3_14_2" index="2" speed="13.89" length="27.20" shape="186.40,798.40 213.60,798.40"/>
    </edge>
    <edge id=":A3_17" function="internal">
        <lane id=":A3_17_0" index="0" speed="10.36" length="7.16" shape="186.40,798.40 193.05,799.35 193.43,799.58"/>
    </edge>
    <edge id=":A3_21" function="internal">
        <lane id=":A3_21_0" index="0" speed="10.36" length="17.36" shape="193.43,799.58 197.80,802.20 200.65,806.95 201.60,813.60"/>
    </edge>
    <edge id=":B0_0" function="internal">
        <lane id=":B0_0_0" index="0" speed="6.51" length="9.03" shape="392.00,213.60 391.65,211.15 390.60,209.40 388.85,208.35 386.40,208.00"/>
    </edge>
    <edge id=":B0_1" function="internal">
        <lane id=":B0_1_0" index="0" speed="13.89" length="27.43" shape="392.00,213.60 392.50,204.98 393.60,198.61 394.70,192.94 395.20,186.40"/>
        <lane id=":B0_1_1" index="1" speed="13.89" length="27.43" shape="395.20,213.60 395.70,204.98 396.80,198.61 397.90,192.94 398.40,186.40"/>
    </edge>
    <edge id=":B0_3" function="internal">
        <lane id=":B0_3_0" index="0" speed="10.36" length="5.01" shape="398.40,213.60 399.11,208.64"/>
    </edge>
    <edge id=":B0_19" function="internal">
        <lane id=":B0_19_0" index="0" speed="10.36" length="19.50" shape="399.11,208.64 399.35,206.95 402.20,202.20 406.95,199.35 413.60,198.40"/>
    </edge>
    <edge id=":B0_4" function="internal">
        <lane id=":B0_4_0" index="0" speed="6.51" length="9.03" shape="413.60,208.00 411.15,208.35 409.40,209.40 408.35,211.15 408.00,213.60"/>
    </edge>
    <edge id=":B0_5" function="internal">
        <lane id=":B0_5_0" index="0" speed="13.89" length="27.20" shape="413.60,208.00 386.40,208.00"/>
        <lane id=":B0_5_1" index="1" speed="13.89" length="27.20" shape="413.60,204.80 386.40,204.80"/>
        <lane id=":B0_5_2" index="2" speed="13.89" length="27.20" shape="413.60,201.60 386.40,201.60"/>
    </edge>
    <edge id=":B0_8" function="internal">
        <lane id=":B0_8_0" index="0" speed="10.36" length="5.01" shape="413.60,201.60 408.64,200.89"/>
    </edge>
    <edge id=":B0_20" function="internal">
        <lane id=":B0_20_0" index="0" speed="10.36" length="19.50" shape="408.64,200.89 406.95,200.65 402.20,197.80 399.35,193.05 398.40,186.40"/>
    </edge>
    <edge id=":B0_9" function="internal">
        <lane id=":B0_9_0" index="0" speed="6.51" length="9.03" shape="408.00,186.40 408.35,188.85 409.40,190.60 411.15,191.65 413.60,192.00"/>
    </edge>
    <edge id=":B0_10" function="internal">
        <lane id=":B0_10_0" index="0" speed="13.89" length="27.20" shape="408.00,186.40 408.00,213.60"/>
        <lane id=":B0_10_1" index="1" speed="13.89" length="27.20" shape="404.80,186.40 404.80,213.60"/>
        <lane id=":B0_10_2" index="2" speed="13.89" length="27.20" shape="401.60,186.40 401.60,213.60"/>
    </edge>
    <edge id=":B0_13" function="internal">
        <lane id=":B0_13_0" index="0" speed="10.36" length="7.16" shape="401.60,186.40 400.65,193.05 400.42,193.43"/>
    </edge>
    <edge id=":B0_21" function="internal">
        <lane id=":B0_21_0" index="0" speed="10.36" length="17.36" shape="400.42,193.43 397.80,197.80 393.05,200.65 386.40,201.60"/>
    </edge>
    <edge id=":B0_14" function="internal">
        <lane id=":B0_14_0" index="0" speed="7.33" length="11.73" shape="386.40,192.00 390.25,191.65 393.00,190.60 394.65,188.85 395.20,186.40"/>
    </edge>
    <edge id=":B0_15" function="internal">
        <lane id=":B0_15_0" index="0" speed="13.89" length="27.20" shape="386.40,192.00 413.60,192.00"/>
        <lane id=":B0_15_1" index="1" speed="13.89" length="27.20" shape="386.40,195.20 413.60,195.20"/>
        <lane id=":B0_15_2" index="2" speed="13.89" length="27.20" shape="386.40,198.40 413.60,198.40"/>
    </edge>
    <edge id=":B0_18" function="internal">
        <lane id=":B0_18_0" index="0" speed="10.36" length="5.01" shape="386.40,198.40 391.36,199.11"/>
    </edge>
    <edge id=":B0_22" function="internal">
        <lane id=":B0_22_0" index="0" speed="10.36" length="19.50" shape="391.36,199.11 393.05,199.35 397.80,202.20 400.65,206.95 401.60,213.60"/>
    </edge>
    <edge id=":B1_0" function="internal">
        <lane id=":B1_0_0" index="0" speed="6.51" length="9.03" shape="392.00,413.60 391.65,411.15 390.60,409.40 388.85,408.35 386.40,408.00"/>
    </edge>
    <edge id=":B1_1" function="internal">
        <lane id=":B1_1_0" index="0" speed="13.89" length="27.20" shape="392.00,413.60 392.00,386.40"/>
        <lane id=":B1_1_1" index="1" speed="13.89" length="27.20" shape="395.20,413.60 395.20,386.40"/>
        <lane id=":B1_1_2" index="2" speed="13.89" length="27.20" shape="398.40,413.60 398.40,386.40"/>
    </edge>
    <edge id=":B1_4" function="internal">
        <lane id=":B1_4_0" index="0" speed="10.36" length="5.01" shape="398.40,413.60 399.11,408.64"/>
    </edge>
    <edge id=":B1_20" function="internal">
        <lane id=":B1_20_0" index="0" speed="10.36" length="19.50" shape="399.11,408.64 399.35,406.95 402.20,402.20 406.95,399.35 413.60,398.40"/>
    </edge>
    <edge id=":B1_5" function="internal">
        <lane id=":B1_5_0" index="0" speed="6.51" length="9.03" shape="413.60,408.00 411.15,408.35 409.40,409.40 408.35,411.15 408.00,413.60"/>
    </edge>
    <edge id=":B1_6" function="internal">
        <lane id=":B1_6_0" index="0" speed="13.89" length="27.20" shape="413.60,408.00 386.40,408.00"/>
        <lane id=":B1_6_1" index="1" speed="13.89" length="27.20" shape="413.60,404.80 386.40,404.80"/>
        <lane id=":B1_6_2" index="2" speed="13.89" length="27.20" shape="413.60,401.60 386.40,401.60"/>
    </edge>
    <edge id=":B1_9" function="internal">
        <lane id=":B1_9_0" index="0" speed="10.36" length="5.01" shape="413.60,401.60 408.64,400.89"/>
    </edge>
    <edge id=":B1_21" function="internal">
        <lane id=":B1_21_0" index="0" speed="10.36" length="19.50" shape="408.64,400.89 406.95,400.65 402.20,397.80 399.35,393.05 398.40,386.40"/>
    </edge>
    <edge id=":B1_10" function="internal">
        <lane id=":B1_10_0" index="0" speed="6.51" length="9.03" shape="408.00,386.40 408.35,388.85 409.40,390.60 411.15,391.65 413.60,392.00"/>
    </edge>
    <edge id=":B1_11" function="internal">
        <lane id=":B1_11_0" index="0" speed="13.89" length="27.20" shape="408.00,386.40 408.00,413.60"/>
        <lane id=":B1_11_1" index="1" speed="13.89" length="27.20" shape="404.80,386.40 404.80,413.60"/>
        <lane id=":B1_11_2" index="2" speed="13.89" length="27.20" shape="401.60,386.40 401.60,413.60"/>
    </edge>
    <edge id=":B1_14" function="internal">
        <lane id=":B1_14_0" index="0" speed="10.36" length="5.01" shape="401.60,386.40 400.89,391.36"/>
    </edge>
    <edge id=":B1_22" function="internal">
        <lane id=":B1_22_0" index="0" speed="10.36" length="19.50" shape="400.89,391.36 400.65,393.05 397.80,397.80 393.05,400.65 386.40,401.60"/>
    </edge>
    <edge id=":B1_15" function="internal">
        <lane id=":B1_15_0" index="0" speed="6.51" length="9.03" shape="386.40,392.00 388.85,391.65 390.60,390.60 391.65,388.85 392.00,386.40"/>
    </edge>
    <edge id=":B1_16" function="internal">
        <lane id=":B1_16_0" index="0" speed="13.89" length="27.20" shape="386.40,392.00 413.60,392.00"/>
        <lane id=":B1_16_1" index="1" speed="13.89" length="27.20" shape="386.40,395.20 413.60,395.20"/>
        <lane id=":B1_16_2" index="2" speed="13.89" length="27.20" shape="386.40,398.40 413.60,398.40"/>
    </edge>
    <edge id=":B1_19" function="internal">
        <lane id=":B1_19_0" index="0" speed="10.36" length="5.01" shape="386.40,398.40 391.36,399.11"/>
    </edge>
    <edge id=":B1_23" function="internal">
        <lane id=":B1_23_0" index="0" speed="10.36" length="19.50" shape="391.36,399.11 393.05,399.35 397.80,402.20 400.65,406.95 401.60,413.60"/>
    </edge>
    <edge id=":B2_0" function="internal">
        <lane id=":B2_0_0" index="0" speed="6.51" length="9.03" shape="392.00,613.60 391.65,611.15 390.60,609.40 388.85,608.35 386.40,608.00"/>
    </edge>
    <edge id=":B2_1" function="internal">
        <lane id=":B2_1_0" index="0" speed="13.89" length="27.20" shape="392.00,613.60 392.00,586.40"/>
        <lane id=":B2_1_1" index="1" speed="13.89" length="27.20" shape="395.20,613.60 395.20,586.40"/>
        <lane id=":B2_1_2" index="2" speed="13.89" length="27.20" shape="398.40,613.60 398.40,586.40"/>
    </edge>
    <edge id=":B2_4" function="internal">
        <lane id=":B2_4_0" index="0" speed="10.36" length="5.01" shape="398.40,613.60 399.11,608.64"/>
    </edge>
    <edge id=":B2_20" function="internal">
        <lane id=":B2_20_0" index="0" speed="10.36" length="19.50" shape="399.11,608.64 399.35,606.95 402.20,602.20 406.95,599.35 413.60,598.40"/>
    </edge>
    <edge id=":B2_5" function="internal">
        <lane id=":B2_5_0" index="0" speed="6.51" length="9.03" shape="413.60,608.00 411.15,608.35 409.40,609.40 408.35,611.15 408.00,613.60"/>
    </edge>
    <edge id=":B2_6" function="internal">
        <lane id=":B2_6_0" index="0" speed="13.89" length="27.20" shape="413.60,608.00 386.40,608.00"/>
        <lane id=":B2_6_1" index="1" speed="13.89" length="27.20" shape="413.60,604.80 386.40,604.80"/>
        <lane id=":B2_6_2" index="2" speed="13.89" length="27.20" shape="413.60,601.60 386.40,601.60"/>
    </edge>
    <edge id=":B2_9" function="internal">
        <lane id=":B2_9_0" index="0" speed="10.36" length="5.01" shape="413.60,601.60 408.64,600.89"/>
    </edge>
    <edge id=":B2_21" function="internal">
        <lane id=":B2_21_0" index="0" speed="10.36" length="19.50" shape="408.64,600.89 406.95,600.65 402.20,597.80 399.35,593.05 398.40,586.40"/>
    </edge>
    <edge id=":B2_10" function="internal">
        <lane id=":B2_10_0" index="0" speed="6.51" length="9.03" shape="408.00,586.40 408.35,588.85 409.40,590.60 411.15,591.65 413.60,592.00"/>
    </edge>
    <edge id=":B2_11" function="internal">
        <lane id=":B2_11_0" index="0" speed="13.89" length="27.20" shape="408.00,586.40 408.00,613.60"/>
        <lane id=":B2_11_1" index="1" speed="13.89" length="27.20" shape="404.80,586.40 404.80,613.60"/>
        <lane id=":B2_11_2" index="2" speed="13.89" length="27.20" shape="401.60,586.40 401.60,613.60"/>
    </edge>
    <edge id=":B2_14" function="internal">
        <lane id=":B2_14_0" index="0" speed="10.36" length="5.01" shape="401.60,586.40 400.89,591.36"/>
    </edge>
    <edge id=":B2_22" function="internal">
        <lane id=":B2_22_0" index="0" speed="10.36" length="19.50" shape="400.89,591.36 400.65,593.05 397.80,597.80 393.05,600.65 386.40,601.60"/>
    </edge>
    <edge id=":B2_15" function="internal">
        <lane id=":B2_15_0" index="0" speed="6.51" length="9.03" shape="386.40,592.00 388.85,591.65 390.60,590.60 391.65,588.85 392.00,586.40"/>
    </edge>
    <edge id=":B2_16" function="internal">
        <lane id=":B2_16_0" index="0" speed="13.89" length="27.20" shape="386.40,592.00 413.60,592.00"/>
        <lane id=":B2_16_1" index="1" speed="13.89" length="27.20" shape="386.40,595.20 413.60,595.20"/>
        <lane id=":B2_16_2" index="2" speed="13.89" length="27.20" shape="386.40,598.40 413.60,598.40"/>
    </edge>
    <edge id=":B2_19" function="internal">
        <lane id=":B2_19_0" index="0" speed="10.36" length="5.01" shape="386.40,598.40 391.36,599.11"/>
    </edge>
    <edge id=":B2_23" function="internal">
        <lane id=":B2_23_0" index="0" speed="10.36" length="19.50" shape="391.36,599.11 393.05,599.35 397.80,602.20 400.65,606.95 401.60,613.60"/>
    </edge>
    <edge id=":B3_0" function="internal">
        <lane id=":B3_0_0" index="0" speed="6.51" length="9.03" shape="392.00,813.60 391.65,811.15 390.60,809.40 388.85,808.35 386.40,808.00"/>
    </edge>
    <edge id=":B3_1" function="internal">
        <lane id=":B3_1_0" index="0" speed="13.89" length="27.20" shape="392.00,813.60 392.00,786.40"/>
        <lane id=":B3_1_1" index="1" speed="13.89" length="27.20" shape="395.20,813.60 395.20,786.40"/>
        <lane id=":B3_1_2" index="2" speed="13.89" length="27.20" shape="398.40,813.60 398.40,786.40"/>
    </edge>
    <edge id=":B3_4" function="internal">
        <lane id=":B3_4_0" index="0" speed="10.36" length="7.16" shape="398.40,813.60 399.35,806.95 399.58,806.57"/>
    </edge>
    <edge id=":B3_19" function="internal">
        <lane id=":B3_19_0" index="0" speed="10.36" length="17.36" shape="399.58,806.57 402.20,802.20 406.95,799.35 413.60,798.40"/>
    </edge>
    <edge id=":B3_5" function="internal">
        <lane id=":B3_5_0" index="0" speed="7.33" length="11.73" shape="413.60,808.00 409.75,808.35 407.00,809.40 405.35,811.15 404.80,813.60"/>
    </edge>
    <edge id=":B3_6" function="internal">
        <lane id=":B3_6_0" index="0" speed="13.89" length="27.20" shape="413.60,808.00 386.40,808.00"/>
        <lane id=":B3_6_1" index="1" speed="13.89" length="27.20" shape="413.60,804.80 386.40,804.80"/>
        <lane id=":B3_6_2" index="2" speed="13.89" length="27.20" shape="413.60,801.60 386.40,801.60"/>
    </edge>
    <edge id=":B3_9" function="internal">
        <lane id=":B3_9_0" index="0" speed="10.36" length="5.01" shape="413.60,801.60 408.64,800.89"/>
    </edge>
    <edge id=":B3_20" function="internal">
        <lane id=":B3_20_0" index="0" speed="10.36" length="19.50" shape="408.64,800.89 406.95,800.65 402.20,797.80 399.35,793.05 398.40,786.40"/>
    </edge>
    <edge id=":B3_10" function="internal">
        <lane id=":B3_10_0" index="0" speed="6.51" length="9.03" shape="408.00,786.40 408.35,788.85 409.40,790.60 411.15,791.65 413.60,792.00"/>
    </edge>
    <edge id=":B3_11" function="internal">
        <lane id=":B3_11_0" index="0" speed="13.89" length="27.43" shape="408.00,786.40 407.50,795.02 406.40,801.39 405.30,807.06 404.80,813.60"/>
        <lane id=":B3_11_1" index="1" speed="13.89" length="27.43" shape="404.80,786.40 404.30,795.02 403.20,801.39 402.10,807.06 401.60,813.60"/>
    </edge>
    <edge id=":B3_13" function="internal">
        <lane id=":B3_13_0" index="0" speed="10.36" length="5.01" shape="401.60,786.40 400.89,791.36"/>
    </edge>
    <edge id=":B3_21" function="internal">
        <lane id=":B3_21_0" index="0" speed="10.36" length="19.50" shape="400.89,791.36 400.65,793.05 397.80,797.80 393.05,800.65 386.40,801.60"/>
    </edge>
    <edge id=":B3_14" function="internal">
        <lane id=":B3_14_0" index="0" speed="6.51" length="9.03" shape="386.40,792.00 388.85,791.65 390.60,790.60 391.65,788.85 392.00,786.40"/>
    </edge>
    <edge id=":B3_15" function="internal">
        <lane id=":B3_15_0" index="0" speed="13.89" length="27.20" shape="386.40,792.00 413.60,792.00"/>
        <lane id=":B3_15_1" index="1" speed="13.89" length="27.20" shape="386.40,795.20 413.60,795.20"/>
        <lane id=":B3_15_2" index="2" speed="13.89" length="27.20" shape="386.40,798.40 413.60,798.40"/>
    </edge>
    <edge id=":B3_18" function="internal">
        <lane id=":B3_18_0" index="0" speed="10.36" length="5.01" shape="386.40,798.40 391.36,799.11"/>
    </edge>
    <edge id=":B3_22" function="internal">
        <lane id=":B3_22_0" index="0" speed="10.36" length="19.50" shape="391.36,799.11 393.05,799.35 397.80,802.20 400.65,806.95 401.60,813.60"/>
    </edge>
    <edge id=":C0_0" function="internal">
        <lane id=":C0_0_0" index="0" speed="6.51" length="9.03" shape="592.00,213.60 591.65,211.15 590.60,209.40 588.85,208.35 586.40,208.00"/>
    </edge>
    <edge id=":C0_1" function="internal">
        <lane id=":C0_1_0" index="0" speed="13.89" length="27.43" shape="592.00,213.60 592.50,204.98 593.60,198.61 594.70,192.94 595.20,186.40"/>
        <lane id=":C0_1_1" index="1" speed="13.89" length="27.43" shape="595.20,213.60 595.70,204.98 596.80,198.61 597.90,192.94 598.40,186.40"/>
    </edge>
    <edge id=":C0_3" function="internal">
        <lane id=":C0_3_0" index="0" speed="10.36" length="5.01" shape="598.40,213.60 599.11,208.64"/>
    </edge>
    <edge id=":C0_19" function="internal">
        <lane id=":C0_19_0" index="0" speed="10.36" length="19.50" shape="599.11,208.64 599.35,206.95 602.20,202.20 606.95,199.35 613.60,198.40"/>
    </edge>
    <edge id=":C0_4" function="internal">
        <lane id=":C0_4_0" index="0" speed="6.51" length="9.03" shape="613.60,208.00 611.15,208.35 609.40,209.40 608.35,211.15 608.00,213.60"/>
    </edge>
    <edge id=":C0_5" function="internal">
        <lane id=":C0_5_0" index="0" speed="13.89" length="27.20" shape="613.60,208.00 586.40,208.00"/>
        <lane id=":C0_5_1" index="1" speed="13.89" length="27.20" shape="613.60,204.80 586.40,204.80"/>
        <lane id=":C0_5_2" index="2" speed="13.89" length="27.20" shape="613.60,201.60 586.40,201.60"/>
    </edge>
    <edge id=":C0_8" function="internal">
        <lane id=":C0_8_0" index="0" speed="10.36" length="5.01" shape="613.60,201.60 608.64,200.89"/>
    </edge>
    <edge id=":C0_20" function="internal">
        <lane id=":C0_20_0" index="0" speed="10.36" length="19.50" shape="608.64,200.89 606.95,200.65 602.20,197.80 599.35,193.05 598.40,186.40"/>
    </edge>
    <edge id=":C0_9" function="internal">
        <lane id=":C0_9_0" index="0" speed="6.51" length="9.03" shape="608.00,186.40 608.35,188.85 609.40,190.60 611.15,191.65 613.60,192.00"/>
    </edge>
    <edge id=":C0_10" function="internal">
        <lane id=":C0_10_0" index="0" speed="13.89" length="27.20" shape="608.00,186.40 608.00,213.60"/>
        <lane id=":C0_10_1" index="1" speed="13.89" length="27.20" shape="604.80,186.40 604.80,213.60"/>
        <lane id=":C0_10_2" index="2" speed="13.89" length="27.20" shape="601.60,186.40 601.60,213.60"/>
    </edge>
    <edge id=":C0_13" function="internal">
        <lane id=":C0_13_0" index="0" speed="10.36" length="7.16" shape="601.60,186.40 600.65,193.05 600.42,193.43"/>
    </edge>
    <edge id=":C0_21" function="internal">
        <lane id=":C0_21_0" index="0" speed="10.36" length="17.36" shape="600.42,193.43 597.80,197.80 593.05,200.65 586.40,201.60"/>
    </edge>
    <edge id=":C0_14" function="internal">
        <lane id=":C0_14_0" index="0" speed="7.33" length="11.73" shape="586.40,192.00 590.25,191.65 593.00,190.60 594.65,188.85 595.20,186.40"/>
    </edge>
    <edge id=":C0_15" function="internal">
        <lane id=":C0_15_0" index="0" speed="13.89" length="27.20" shape="586.40,192.00 613.60,192.00"/>
        <lane id=":C0_15_1" index="1" speed="13.89" length="27.20" shape="586.40,195.20 613.60,195.20"/>
        <lane id=":C0_15_2" index="2" speed="13.89" length="27.20" shape="586.40,198.40 613.60,198.40"/>
    </edge>
    <edge id=":C0_18" function="internal">
        <lane id=":C0_18_0" index="0" speed="10.36" length="5.01" shape="586.40,198.40 591.36,199.11"/>
    </edge>
    <edge id=":C0_22" function="internal">
        <lane id=":C0_22_0" index="0" speed="10.36" length="19.50" shape="591.36,199.11 593.05,199.35 597.80,202.20 600.65,206.95 601.60,213.60"/>
    </edge>
    <edge id=":C1_0" function="internal">
        <lane id=":C1_0_0" index="0" speed="6.51" length="9.03" shape="592.00,413.60 591.65,411.15 590.60,409.40 588.85,408.35 586.40,408.00"/>
    </edge>
    <edge id=":C1_1" function="internal">
        <lane id=":C1_1_0" index="0" speed="13.89" length="27.20" shape="592.00,413.60 592.00,386.40"/>
        <lane id=":C1_1_1" index="1" speed="13.89" length="27.20" shape="595.20,413.60 595.20,386.40"/>
        <lane id=":C1_1_2" index="2" speed="13.89" length="27.20" shape="598.40,413.60 598.40,386.40"/>
    </edge>
    <edge id=":C1_4" function="internal">
        <lane id=":C1_4_0" index="0" speed="10.36" length="5.01" shape="598.40,413.60 599.11,408.64"/>
    </edge>
    <edge id=":C1_20" function="internal">
        <lane id=":C1_20_0" index="0" speed="10.36" length="19.50" shape="599.11,408.64 599.35,406.95 602.20,402.20 606.95,399.35 613.60,398.40"/>
    </edge>
    <edge id=":C1_5" function="internal">
        <lane id=":C1_5_0" index="0" speed="6.51" length="9.03" shape="613.60,408.00 611.15,408.35 609.40,409.40 608.35,411.15 608.00,413.60"/>
    </edge>
    <edge id=":C1_6" function="internal">
        <lane id=":C1_6_0" index="0" speed="13.89" length="27.20" shape="613.60,408.00 586.40,408.00"/>
        <lane id=":C1_6_1" index="1" speed="13.89" length="27.20" shape="613.60,404.80 586.40,404.80"/>
        <lane id=":C1_6_2" index="2" speed="13.89" length="27.20" shape="613.60,401.60 586.40,401.60"/>
    </edge>
    <edge id=":C1_9" function="internal">
        <lane id=":C1_9_0" index="0" speed="10.36" length="5.01" shape="613.60,401.60 608.64,400.89"/>
    </edge>
    <edge id=":C1_21" function="internal">
        <lane id=":C1_21_0" index="0" speed="10.36" length="19.50" shape="608.64,400.89 606.95,400.65 602.20,397.80 599.35,393.05 598.40,386.40"/>
    </edge>
    <edge id=":C1_10" function="internal">
        <lane id=":C1_10_0" index="0" speed="6.51" length="9.03" shape="608.00,386.40 608.35,388.85 609.40,390.60 611.15,391.65 613.60,392.00"/>
    </edge>
    <edge id=":C1_11" function="internal">
        <lane id=":C1_11_0" index="0" speed="13.89" length="27.20" shape="608.00,386.40 608.00,413.60"/>
        <lane id=":C1_11_1" index="1" speed="13.89" length="27.20" shape="604.80,386.40 604.80,413.60"/>
        <lane id=":C1_11_2" index="2" speed="13.89" length="27.20" shape="601.60,386.40 601.60,413.60"/>
    </edge>
    <edge id=":C1_14" function="internal">
        <lane id=":C1_14_0" index="0" speed="10.36" length="5.01" shape="601.60,386.40 600.89,391.36"/>
    </edge>
    <edge id=":C1_22" function="internal">
        <lane id=":C1_22_0" index="0" speed="10.36" length="19.50" shape="600.89,391.36 600.65,393.05 597.80,397.80 593.05,400.65 586.40,401.60"/>
    </edge>
    <edge id=":C1_15" function="internal">
        <lane id=":C1_15_0" index="0" speed="6.51" length="9.03" shape="586.40,392.00 588.85,391.65 590.60,390.60 591.65,388.85 592.00,386.40"/>
    </edge>
    <edge id=":C1_16" function="internal">
        <lane id=":C1_16_0" index="0" speed="13.89" length="27.20" shape="586.40,392.00 613.60,392.00"/>
        <lane id=":C1_16_1" index="1" speed="13.89" length="27.20" shape="586.40,395.20 613.60,395.20"/>
        <lane id=":C1_16_2" index="2" speed="13.89" length="27.20" shape="586.40,398.40 613.60,398.40"/>
    </edge>
    <edge id=":C1_19" function="internal">
        <lane id=":C1_19_0" index="0" speed="10.36" length="5.01" shape="586.40,398.40 591.36,399.11"/>
    </edge>
    <edge id=":C1_23" function="internal">
        <lane id=":C1_23_0" index="0" speed="10.36" length="19.50" shape="591.36,399.11 593.05,399.35 597.80,402.20 600.65,406.95 601.60,413.60"/>
    </edge>
    <edge id=":C2_0" function="internal">
        <lane id=":C2_0_0" index="0" speed="6.51" length="9.03" shape="592.00,613.60 591.65,611.15 590.60,609.40 588.85,608.35 586.40,608.00"/>
    </edge>
    <edge id=":C2_1" function="internal">
        <lane id=":C2_1_0" index="0" speed="13.89" length="27.20" shape="592.00,613.60 592.00,586.40"/>
        <lane id=":C2_1_1" index="1" speed="13.89" length="27.20" shape="595.20,613.60 595.20,586.40"/>
        <lane id=":C2_1_2" index="2" speed="13.89" length="27.20" shape="598.40,613.60 598.40,586.40"/>
    </edge>
    <edge id=":C2_4" function="internal">
        <lane id=":C2_4_0" index="0" speed="10.36" length="5.01" shape="598.40,613.60 599.11,608.64"/>
    </edge>
    <edge id=":C2_20" function="internal">
        <lane id=":C2_20_0" index="0" speed="10.36" length="19.50" shape="599.11,608.64 599.35,606.95 602.20,602.20 606.95,599.35 613.60,598.40"/>
    </edge>
    <edge id=":C2_5" function="internal">
        <lane id=":C2_5_0" index="0" speed="6.51" length="9.03" shape="613.60,608.00 611.15,608.35 609.40,609.40 608.35,611.15 608.00,613.60"/>
    </edge>
    <edge id=":C2_6" function="internal">
        <lane id=":C2_6_0" index="0" speed="13.89" length="27.20" shape="613.60,608.00 586.40,608.00"/>
        <lane id=":C2_6_1" index="1" speed="13.89" length="27.20" shape="613.60,604.80 586.40,604.80"/>
        <lane id=":C2_6_2" index="2" speed="13.89" length="27.20" shape="613.60,601.60 586.40,601.60"/>
    </edge>
    <edge id=":C2_9" function="internal">
        <lane id=":C2_9_0" index="0" speed="10.36" length="5.01" shape="613.60,601.60 608.64,600.89"/>
    </edge>
    <edge id=":C2_21" function="internal">
        <lane id=":C2_21_0" index="0" speed="10.36" length="19.50" shape="608.64,600.89 606.95,600.65 602.20,597.80 599.35,593.05 598.40,586.40"/>
    </edge>
    <edge id=":C2_10" function="internal">
        <lane id=":C2_10_0" index="0" speed="6.51" length="9.03" shape="608.00,586.40 608.35,588.85 609.40,590.60 611.15,591.65 613.60,592.00"/>
    </edge>
    <edge id=":C2_11" function="internal">
        <lane id=":C2_11_0" index="0" speed="13.89" length="27.20" shape="608.00,586.40 608.00,613.60"/>
        <lane id=":C2_11_1" index="1" speed="13.89" length="27.20" shape="604.80,586.40 604.80,613.60"/>
        <lane id=":C2_11_2" index="2" speed="13.89" length="27.20" shape="601.60,586.40 601.60,613.60"/>
    </edge>
    <edge id=":C2_14" function="internal">
        <lane id=":C2_14_0" index="0" speed="10.36" length="5.01" shape="601.60,586.40 600.89,591.36"/>
    </edge>
    <edge id=":C2_22" function="internal">
        <lane id=":C2_22_0" index="0" speed="10.36" length="19.50" shape="600.89,591.36 600.65,593.05 597.80,597.80 593.05,600.65 586.40,601.60"/>
    </edge>
    <edge id=":C2_15" function="internal">
        <lane id=":C2_15_0" index="0" speed="6.51" length="9.03" shape="586.40,592.00 588.85,591.65 590.60,590.60 591.65,588.85 592.00,586.40"/>
    </edge>
    <edge id=":C2_16" function="internal">
        <lane id=":C2_16_0" index="0" speed="13.89" length="27.20" shape="586.40,592.00 613.60,592.00"/>
        <lane id=":C2_16_1" index="1" speed="13.89" length="27.20" shape="586.40,595.20 613.60,595.20"/>
        <lane id=":C2_16_2" index="2" speed="13.89" length="27.20" shape="586.40,598.40 613.60,598.40"/>
    </edge>
    <edge id=":C2_19" function="internal">
        <lane id=":C2_19_0" index="0" speed="10.36" length="5.01" shape="586.40,598.40 591.36,599.11"/>
    </edge>
    <edge id=":C2_23" function="internal">
        <lane id=":C2_23_0" index="0" speed="10.36" length="19.50" shape="591.36,599.11 593.05,599.35 597.80,602.20 600.65,606.95 601.60,613.60"/>
    </edge>
    <edge id=":C3_0" function="internal">
        <lane id=":C3_0_0" index="0" speed="6.51" length="9.03" shape="592.00,813.60 591.65,811.15 590.60,809.40 588.85,808.35 586.40,808.00"/>
    </edge>
    <edge id=":C3_1" function="internal">
        <lane id=":C3_1_0" index="0" speed="13.89" length="27.20" shape="592.00,813.60 592.00,786.40"/>
        <lane id=":C3_1_1" index="1" speed="13.89" length="27.20" shape="595.20,813.60 595.20,786.40"/>
        <lane id=":C3_1_2" index="2" speed="13.89" length="27.20" shape="598.40,813.60 598.40,786.40"/>
    </edge>
    <edge id=":C3_4" function="internal">
        <lane id=":C3_4_0" index="0" speed="10.36" length="7.16" shape="598.40,813.60 599.35,806.95 599.58,806.57"/>
    </edge>
    <edge id=":C3_19" function="internal">
        <lane id=":C3_19_0" index="0" speed="10.36" length="17.36" shape="599.58,806.57 602.20,802.20 606.95,799.35 613.60,798.40"/>
    </edge>
    <edge id=":C3_5" function="internal">
        <lane id=":C3_5_0" index="0" speed="7.33" length="11.73" shape="613.60,808.00 609.75,808.35 607.00,809.40 605.35,811.15 604.80,813.60"/>
    </edge>
    <edge id=":C3_6" function="internal">
        <lane id=":C3_6_0" index="0" speed="13.89" length="27.20" shape="613.60,808.00 586.40,808.00"/>
        <lane id=":C3_6_1" index="1" speed="13.89" length="27.20" shape="613.60,804.80 586.40,804.80"/>
        <lane id=":C3_6_2" index="2" speed="13.89" length="27.20" shape="613.60,801.60 586.40,801.60"/>
    </edge>
    <edge id=":C3_9" function="internal">
        <lane id=":C3_9_0" index="0" speed="10.36" length="5.01" shape="613.60,801.60 608.64,800.89"/>
    </edge>
    <edge id=":C3_20" function="internal">
        <lane id=":C3_20_0" index="0" speed="10.36" length="19.50" shape="608.64,800.89 606.95,800.65 602.20,797.80 599.35,793.05 598.40,786.40"/>
    </edge>
    <edge id=":C3_10" function="internal">
        <lane id=":C3_10_0" index="0" speed="6.51" length="9.03" shape="608.00,786.40 608.35,788.85 609.40,790.60 611.15,791.65 613.60,792.00"/>
    </edge>
    <edge id=":C3_11" function="internal">
        <lane id=":C3_11_0" index="0" speed="13.89" length="27.43" shape="608.00,786.40 607.50,795.02 606.40,801.39 605.30,807.06 604.80,813.60"/>
        <lane id=":C3_11_1" index="1" speed="13.89" length="27.43" shape="604.80,786.40 604.30,795.02 603.20,801.39 602.10,807.06 601.60,813.60"/>
    </edge>
    <edge id=":C3_13" function="internal">
        <lane id=":C3_13_0" index="0" speed="10.36" length="5.01" shape="601.60,786.40 600.89,791.36"/>
    </edge>
    <edge id=":C3_21" function="internal">
        <lane id=":C3_21_0" index="0" speed="10.36" length="19.50" shape="600.89,791.36 600.65,793.05 597.80,797.80 593.05,800.65 586.40,801.60"/>
    </edge>
    <edge id=":C3_14" function="internal">
        <lane id=":C3_14_0" index="0" speed="6.51" length="9.03" shape="586.40,792.00 588.85,791.65 590.60,790.60 591.65,788.85 592.00,786.40"/>
    </edge>
    <edge id=":C3_15" function="internal">
        <lane id=":C3_15_0" index="0" speed="13.89" length="27.20" shape="586.40,792.00 613.60,792.00"/>
        <lane id=":C3_15_1" index="1" speed="13.89" length="27.20" shape="586.40,795.20 613.60,795.20"/>
        <lane id=":C3_15_2" index="2" speed="13.89" length="27.20" shape="586.40,798.40 613.60,798.40"/>
    </edge>
    <edge id=":C3_18" function="internal">
        <lane id=":C3_18_0" index="0" speed="10.36" length="5.01" shape="586.40,798.40 591.36,799.11"/>
    </edge>
    <edge id=":C3_22" function="internal">
        <lane id=":C3_22_0" index="0" speed="10.36" length="19.50" shape="591.36,799.11 593.05,799.35 597.80,802.20 600.65,806.95 601.60,813.60"/>
    </edge>
    <edge id=":D0_0" function="internal">
        <lane id=":D0_0_0" index="0" speed="6.51" length="9.03" shape="792.00,213.60 791.65,211.15 790.60,209.40 788.85,208.35 786.40,208.00"/>
    </edge>
    <edge id=":D0_1" function="internal">
        <lane id=":D0_1_0" index="0" speed="13.89" length="27.43" shape="792.00,213.60 792.50,204.98 793.60,198.61 794.70,192.94 795.20,186.40"/>
        <lane id=":D0_1_1" index="1" speed="13.89" length="27.43" shape="795.20,213.60 795.70,204.98 796.80,198.61 797.90,192.94 798.40,186.40"/>
    </edge>
    <edge id=":D0_3" function="internal">
        <lane id=":D0_3_0" index="0" speed="10.36" length="5.01" shape="798.40,213.60 799.11,208.64"/>
    </edge>
    <edge id=":D0_18" function="internal">
        <lane id=":D0_18_0" index="0" speed="10.36" length="19.50" shape="799.11,208.64 799.35,206.95 802.20,202.20 806.95,199.35 813.60,198.40"/>
    </edge>
    <edge id=":D0_4" function="internal">
        <lane id=":D0_4_0" index="0" speed="6.51" length="9.03" shape="813.60,208.00 811.15,208.35 809.40,209.40 808.35,211.15 808.00,213.60"/>
    </edge>
    <edge id=":D0_5" function="internal">
        <lane id=":D0_5_0" index="0" speed="13.89" length="27.20" shape="813.60,208.00 786.40,208.00"/>
        <lane id=":D0_5_1" index="1" speed="13.89" length="27.20" shape="813.60,204.80 786.40,204.80"/>
        <lane id=":D0_5_2" index="2" speed="13.89" length="27.20" shape="813.60,201.60 786.40,201.60"/>
    </edge>
    <edge id=":D0_8" function="internal">
        <lane id=":D0_8_0" index="0" speed="10.36" length="7.16" shape="813.60,201.60 806.95,200.65 806.57,200.42"/>
    </edge>
    <edge id=":D0_19" function="internal">
        <lane id=":D0_19_0" index="0" speed="10.36" length="17.36" shape="806.57,200.42 802.20,197.80 799.35,193.05 798.40,186.40"/>
    </edge>
    <edge id=":D0_9" function="internal">
        <lane id=":D0_9_0" index="0" speed="7.33" length="11.73" shape="808.00,186.40 808.35,190.25 809.40,193.00 811.15,194.65 813.60,195.20"/>
    </edge>
    <edge id=":D0_10" function="internal">
        <lane id=":D0_10_0" index="0" speed="13.89" length="27.20" shape="808.00,186.40 808.00,213.60"/>
        <lane id=":D0_10_1" index="1" speed="13.89" length="27.20" shape="804.80,186.40 804.80,213.60"/>
        <lane id=":D0_10_2" index="2" speed="13.89" length="27.20" shape="801.60,186.40 801.60,213.60"/>
    </edge>
    <edge id=":D0_13" function="internal">
        <lane id=":D0_13_0" index="0" speed="10.36" length="7.16" shape="801.60,186.40 800.65,193.05 800.42,193.43"/>
    </edge>
    <edge id=":D0_20" function="internal">
        <lane id=":D0_20_0" index="0" speed="10.36" length="17.36" shape="800.42,193.43 797.80,197.80 793.05,200.65 786.40,201.60"/>
    </edge>
    <edge id=":D0_14" function="internal">
        <lane id=":D0_14_0" index="0" speed="7.33" length="11.73" shape="786.40,192.00 790.25,191.65 793.00,190.60 794.65,188.85 795.20,186.40"/>
    </edge>
    <edge id=":D0_15" function="internal">
        <lane id=":D0_15_0" index="0" speed="13.89" length="27.43" shape="786.40,192.00 795.02,192.50 801.39,193.60 807.06,194.70 813.60,195.20"/>
        <lane id=":D0_15_1" index="1" speed="13.89" length="27.43" shape="786.40,195.20 795.02,195.70 801.39,196.80 807.06,197.90 813.60,198.40"/>
    </edge>
    <edge id=":D0_17" function="internal">
        <lane id=":D0_17_0" index="0" speed="10.36" length="5.01" shape="786.40,198.40 791.36,199.11"/>
    </edge>
    <edge id=":D0_21" function="internal">
        <lane id=":D0_21_0" index="0" speed="10.36" length="19.50" shape="791.36,199.11 793.05,199.35 797.80,202.20 800.65,206.95 801.60,213.60"/>
    </edge>
    <edge id=":D1_0" function="internal">
        <lane id=":D1_0_0" index="0" speed="6.51" length="9.03" shape="792.00,413.60 791.65,411.15 790.60,409.40 788.85,408.35 786.40,408.00"/>
    </edge>
    <edge id=":D1_1" function="internal">
        <lane id=":D1_1_0" index="0" speed="13.89" length="27.20" shape="792.00,413.60 792.00,386.40"/>
        <lane id=":D1_1_1" index="1" speed="13.89" length="27.20" shape="795.20,413.60 795.20,386.40"/>
        <lane id=":D1_1_2" index="2" speed="13.89" length="27.20" shape="798.40,413.60 798.40,386.40"/>
    </edge>
    <edge id=":D1_4" function="internal">
        <lane id=":D1_4_0" index="0" speed="10.36" length="5.01" shape="798.40,413.60 799.11,408.64"/>
    </edge>
    <edge id=":D1_19" function="internal">
        <lane id=":D1_19_0" index="0" speed="10.36" length="19.50" shape="799.11,408.64 799.35,406.95 802.20,402.20 806.95,399.35 813.60,398.40"/>
    </edge>
    <edge id=":D1_5" function="internal">
        <lane id=":D1_5_0" index="0" speed="6.51" length="9.03" shape="813.60,408.00 811.15,408.35 809.40,409.40 808.35,411.15 808.00,413.60"/>
    </edge>
    <edge id=":D1_6" function="internal">
        <lane id=":D1_6_0" index="0" speed="13.89" length="27.20" shape="813.60,408.00 786.40,408.00"/>
        <lane id=":D1_6_1" index="1" speed="13.89" length="27.20" shape="813.60,404.80 786.40,404.80"/>
        <lane id=":D1_6_2" index="2" speed="13.89" length="27.20" shape="813.60,401.60 786.40,401.60"/>
    </edge>
    <edge id=":D1_9" function="internal">
        <lane id=":D1_9_0" index="0" speed="10.36" length="7.16" shape="813.60,401.60 806.95,400.65 806.57,400.42"/>
    </edge>
    <edge id=":D1_20" function="internal">
        <lane id=":D1_20_0" index="0" speed="10.36" length="17.36" shape="806.57,400.42 802.20,397.80 799.35,393.05 798.40,386.40"/>
    </edge>
    <edge id=":D1_10" function="internal">
        <lane id=":D1_10_0" index="0" speed="7.33" length="11.73" shape="808.00,386.40 808.35,390.25 809.40,393.00 811.15,394.65 813.60,395.20"/>
    </edge>
    <edge id=":D1_11" function="internal">
        <lane id=":D1_11_0" index="0" speed="13.89" length="27.20" shape="808.00,386.40 808.00,413.60"/>
        <lane id=":D1_11_1" index="1" speed="13.89" length="27.20" shape="804.80,386.40 804.80,413.60"/>
        <lane id=":D1_11_2" index="2" speed="13.89" length="27.20" shape="801.60,386.40 801.60,413.60"/>
    </edge>
    <edge id=":D1_14" function="internal">
        <lane id=":D1_14_0" index="0" speed="10.36" length="5.01" shape="801.60,386.40 800.89,391.36"/>
    </edge>
    <edge id=":D1_21" function="internal">
        <lane id=":D1_21_0" index="0" speed="10.36" length="19.50" shape="800.89,391.36 800.65,393.05 797.80,397.80 793.05,400.65 786.40,401.60"/>
    </edge>
    <edge id=":D1_15" function="internal">
        <lane id=":D1_15_0" index="0" speed="6.51" length="9.03" shape="786.40,392.00 788.85,391.65 790.60,390.60 791.65,388.85 792.00,386.40"/>
    </edge>
    <edge id=":D1_16" function="internal">
        <lane id=":D1_16_0" index="0" speed="13.89" length="27.43" shape="786.40,392.00 795.02,392.50 801.39,393.60 807.06,394.70 813.60,395.20"/>
        <lane id=":D1_16_1" index="1" speed="13.89" length="27.43" shape="786.40,395.20 795.02,395.70 801.39,396.80 807.06,397.90 813.60,398.40"/>
    </edge>
    <edge id=":D1_18" function="internal">
        <lane id=":D1_18_0" index="0" speed="10.36" length="5.01" shape="786.40,398.40 791.36,399.11"/>
    </edge>
    <edge id=":D1_22" function="internal">
        <lane id=":D1_22_0" index="0" speed="10.36" length="19.50" shape="791.36,399.11 793.05,399.35 797.80,402.20 800.65,406.95 801.60,413.60"/>
    </edge>
    <edge id=":D2_0" function="internal">
        <lane id=":D2_0_0" index="0" speed="6.51" length="9.03" shape="792.00,613.60 791.65,611.15 790.60,609.40 788.85,608.35 786.40,608.00"/>
    </edge>
    <edge id=":D2_1" function="internal">
        <lane id=":D2_1_0" index="0" speed="13.89" length="27.20" shape="792.00,613.60 792.00,586.40"/>
        <lane id=":D2_1_1" index="1" speed="13.89" length="27.20" shape="795.20,613.60 795.20,586.40"/>
        <lane id=":D2_1_2" index="2" speed="13.89" length="27.20" shape="798.40,613.60 798.40,586.40"/>
    </edge>
    <edge id=":D2_4" function="internal">
        <lane id=":D2_4_0" index="0" speed="10.36" length="5.01" shape="798.40,613.60 799.11,608.64"/>
    </edge>
    <edge id=":D2_19" function="internal">
        <lane id=":D2_19_0" index="0" speed="10.36" length="19.50" shape="799.11,608.64 799.35,606.95 802.20,602.20 806.95,599.35 813.60,598.40"/>
    </edge>
    <edge id=":D2_5" function="internal">
        <lane id=":D2_5_0" index="0" speed="6.51" length="9.03" shape="813.60,608.00 811.15,608.35 809.40,609.40 808.35,611.15 808.00,613.60"/>
    </edge>
    <edge id=":D2_6" function="internal">
        <lane id=":D2_6_0" index="0" speed="13.89" length="27.20" shape="813.60,608.00 786.40,608.00"/>
        <lane id=":D2_6_1" index="1" speed="13.89" length="27.20" shape="813.60,604.80 786.40,604.80"/>
        <lane id=":D2_6_2" index="2" speed="13.89" length="27.20" shape="813.60,601.60 786.40,601.60"/>
    </edge>
    <edge id=":D2_9" function="internal">
        <lane id=":D2_9_0" index="0" speed="10.36" length="7.16" shape="813.60,601.60 806.95,600.65 806.57,600.42"/>
    </edge>
    <edge id=":D2_20" function="internal">
        <lane id=":D2_20_0" index="0" speed="10.36" length="17.36" shape="806.57,600.42 802.20,597.80 799.35,593.05 798.40,586.40"/>
    </edge>
    <edge id=":D2_10" function="internal">
        <lane id=":D2_10_0" index="0" speed="7.33" length="11.73" shape="808.00,586.40 808.35,590.25 809.40,593.00 811.15,594.65 813.60,595.20"/>
    </edge>
    <edge id=":D2_11" function="internal">
        <lane id=":D2_11_0" index="0" speed="13.89" length="27.20" shape="808.00,586.40 808.00,613.60"/>
        <lane id=":D2_11_1" index="1" speed="13.89" length="27.20" shape="804.80,586.40 804.80,613.60"/>
        <lane id=":D2_11_2" index="2" speed="13.89" length="27.20" shape="801.60,586.40 801.60,613.60"/>
    </edge>
    <edge id=":D2_14" function="internal">
        <lane id=":D2_14_0" index="0" speed="10.36" length="5.01" shape="801.60,586.40 800.89,591.36"/>
    </edge>
    <edge id=":D2_21" function="internal">
        <lane id=":D2_21_0" index="0" speed="10.36" length="19.50" shape="800.89,591.36 800.65,593.05 797.80,597.80 793.05,600.65 786.40,601.60"/>
    </edge>
    <edge id=":D2_15" function="internal">
        <lane id=":D2_15_0" index="0" speed="6.51" length="9.03" shape="786.40,592.00 788.85,591.65 790.60,590.60 791.65,588.85 792.00,586.40"/>
    </edge>
    <edge id=":D2_16" function="internal">
        <lane id=":D2_16_0" index="0" speed="13.89" length="27.43" shape="786.40,592.00 795.02,592.50 801.39,593.60 807.06,594.70 813.60,595.20"/>
        <lane id=":D2_16_1" index="1" speed="13.89" length="27.43" shape="786.40,595.20 795.02,595.70 801.39,596.80 807.06,597.90 813.60,598.40"/>
    </edge>
    <edge id=":D2_18" function="internal">
        <lane id=":D2_18_0" index="0" speed="10.36" length="5.01" shape="786.40,598.40 791.36,599.11"/>
    </edge>
    <edge id=":D2_22" function="internal">
        <lane id=":D2_22_0" index="0" speed="10.36" length="19.50" shape="791.36,599.11 793.05,599.35 797.80,602.20 800.65,606.95 801.60,613.60"/>
    </edge>
    <edge id=":D3_0" function="internal">
        <lane id=":D3_0_0" index="0" speed="6.51" length="9.03" shape="792.00,813.60 791.65,811.15 790.60,809.40 788.85,808.35 786.40,808.00"/>
    </edge>
    <edge id=":D3_1" function="internal">
        <lane id=":D3_1_0" index="0" speed="13.89" length="27.20" shape="792.00,813.60 792.00,786.40"/>
        <lane id=":D3_1_1" index="1" speed="13.89" length="27.20" shape="795.20,813.60 795.20,786.40"/>
        <lane id=":D3_1_2" index="2" speed="13.89" length="27.20" shape="798.40,813.60 798.40,786.40"/>
    </edge>
    <edge id=":D3_4" function="internal">
        <lane id=":D3_4_0" index="0" speed="10.36" length="7.16" shape="798.40,813.60 799.35,806.95 799.58,806.57"/>
    </edge>
    <edge id=":D3_18" function="internal">
        <lane id=":D3_18_0" index="0" speed="10.36" length="17.36" shape="799.58,806.57 802.20,802.20 806.95,799.35 813.60,798.40"/>
    </edge>
    <edge id=":D3_5" function="internal">
        <lane id=":D3_5_0" index="0" speed="7.33" length="11.73" shape="813.60,808.00 809.75,808.35 807.00,809.40 805.35,811.15 804.80,813.60"/>
    </edge>
    <edge id=":D3_6" function="internal">
        <lane id=":D3_6_0" index="0" speed="13.89" length="27.20" shape="813.60,808.00 786.40,808.00"/>
        <lane id=":D3_6_1" index="1" speed="13.89" length="27.20" shape="813.60,804.80 786.40,804.80"/>
        <lane id=":D3_6_2" index="2" speed="13.89" length="27.20" shape="813.60,801.60 786.40,801.60"/>
    </edge>
    <edge id=":D3_9" function="internal">
        <lane id=":D3_9_0" index="0" speed="10.36" length="7.16" shape="813.60,801.60 806.95,800.65 806.57,800.42"/>
    </edge>
    <edge id=":D3_19" function="internal">
        <lane id=":D3_19_0" index="0" speed="10.36" length="17.36" shape="806.57,800.42 802.20,797.80 799.35,793.05 798.40,786.40"/>
    </edge>
    <edge id=":D3_10" function="internal">
        <lane id=":D3_10_0" index="0" speed="7.33" length="11.73" shape="808.00,786.40 808.35,790.25 809.40,793.00 811.15,794.65 813.60,795.20"/>
    </edge>
    <edge id=":D3_11" function="internal">
        <lane id=":D3_11_0" index="0" speed="13.89" length="27.43" shape="808.00,786.40 807.50,795.02 806.40,801.39 805.30,807.06 804.80,813.60"/>
        <lane id=":D3_11_1" index="1" speed="13.89" length="27.43" shape="804.80,786.40 804.30,795.02 803.20,801.39 802.10,807.06 801.60,813.60"/>
    </edge>
    <edge id=":D3_13" function="internal">
        <lane id=":D3_13_0" index="0" speed="10.36" length="5.01" shape="801.60,786.40 800.89,791.36"/>
    </edge>
    <edge id=":D3_20" function="internal">
        <lane id=":D3_20_0" index="0" speed="10.36" length="19.50" shape="800.89,791.36 800.65,793.05 797.80,797.80 793.05,800.65 786.40,801.60"/>
    </edge>
    <edge id=":D3_14" function="internal">
        <lane id=":D3_14_0" index="0" speed="6.51" length="9.03" shape="786.40,792.00 788.85,791.65 790.60,790.60 791.65,788.85 792.00,786.40"/>
    </edge>
    <edge id=":D3_15" function="internal">
        <lane id=":D3_15_0" index="0" speed="13.89" length="27.43" shape="786.40,792.00 795.02,792.50 801.39,793.60 807.06,794.70 813.60,795.20"/>
        <lane id=":D3_15_1" index="1" speed="13.89" length="27.43" shape="786.40,795.20 795.02,795.70 801.39,796.80 807.06,797.90 813.60,798.40"/>
    </edge>
    <edge id=":D3_17" function="internal">
        <lane id=":D3_17_0" index="0" speed="10.36" length="5.01" shape="786.40,798.40 791.36,799.11"/>
    </edge>
    <edge id=":D3_21" function="internal">
        <lane id=":D3_21_0" index="0" speed="10.36" length="19.50" shape="791.36,799.11 793.05,799.35 797.80,802.20 800.65,806.95 801.60,813.60"/>
    </edge>

    <edge id="A0A1" from="A0" to="A1" priority="-1">
        <lane id="A0A1_0" index="0" speed="13.89" length="172.80" shape="208.00,213.60 208.00,386.40"/>
        <lane id="A0A1_1" index="1" speed="13.89" length="172.80" shape="204.80,213.60 204.80,386.40"/>
        <lane id="A0A1_2" index="2" speed="13.89" length="172.80" shape="201.60,213.60 201.60,386.40"/>
    </edge>
    <edge id="A0B0" from="A0" to="B0" priority="-1">
        <lane id="A0B0_0" index="0" speed="13.89" length="172.80" shape="213.60,192.00 386.40,192.00"/>
        <lane id="A0B0_1" index="1" speed="13.89" length="172.80" shape="213.60,195.20 386.40,195.20"/>
        <lane id="A0B0_2" index="2" speed="13.89" length="172.80" shape="213.60,198.40 386.40,198.40"/>
    </edge>
    <edge id="A0bottom0" from="A0" to="bottom0" priority="-1">
        <lane id="A0bottom0_0" index="0" speed="13.89" length="186.40" shape="195.20,186.40 195.20,0.00"/>
        <lane id="A0bottom0_1" index="1" speed="13.89" length="186.40" shape="198.40,186.40 198.40,0.00"/>
    </edge>
    <edge id="A0left0" from="A0" to="left0" priority="-1">
        <lane id="A0left0_0" index="0" speed="13.89" length="186.40" shape="186.40,204.80 0.00,204.80"/>
        <lane id="A0left0_1" index="1" speed="13.89" length="186.40" shape="186.40,201.60 0.00,201.60"/>
    </edge>
    <edge id="A1A0" from="A1" to="A0" priority="-1">
        <lane id="A1A0_0" index="0" speed="13.89" length="172.80" shape="192.00,386.40 192.00,213.60"/>
        <lane id="A1A0_1" index="1" speed="13.89" length="172.80" shape="195.20,386.40 195.20,213.60"/>
        <lane id="A1A0_2" index="2" speed="13.89" length="172.80" shape="198.40,386.40 198.40,213.60"/>
    </edge>
    <edge id="A1A2" from="A1" to="A2" priority="-1">
        <lane id="A1A2_0" index="0" speed="13.89" length="172.80" shape="208.00,413.60 208.00,586.40"/>
        <lane id="A1A2_1" index="1" speed="13.89" length="172.80" shape="204.80,413.60 204.80,586.40"/>
        <lane id="A1A2_2" index="2" speed="13.89" length="172.80" shape="201.60,413.60 201.60,586.40"/>
    </edge>
    <edge id="A1B1" from="A1" to="B1" priority="-1">
        <lane id="A1B1_0" index="0" speed="13.89" length="172.80" shape="213.60,392.00 386.40,392.00"/>
        <lane id="A1B1_1" index="1" speed="13.89" length="172.80" shape="213.60,395.20 386.40,395.20"/>
        <lane id="A1B1_2" index="2" speed="13.89" length="172.80" shape="213.60,398.40 386.40,398.40"/>
    </edge>
    <edge id="A1left1" from="A1" to="left1" priority="-1">
        <lane id="A1left1_0" index="0" speed="13.89" length="186.40" shape="186.40,404.80 0.00,404.80"/>
        <lane id="A1left1_1" index="1" speed="13.89" length="186.40" shape="186.40,401.60 0.00,401.60"/>
    </edge>
    <edge id="A2A1" from="A2" to="A1" priority="-1">
        <lane id="A2A1_0" index="0" speed="13.89" length="172.80" shape="192.00,586.40 192.00,413.60"/>
        <lane id="A2A1_1" index="1" speed="13.89" length="172.80" shape="195.20,586.40 195.20,413.60"/>
        <lane id="A2A1_2" index="2" speed="13.89" length="172.80" shape="198.40,586.40 198.40,413.60"/>
    </edge>
    <edge id="A2A3" from="A2" to="A3" priority="-1">
        <lane id="A2A3_0" index="0" speed="13.89" length="172.80" shape="208.00,613.60 208.00,786.40"/>
        <lane id="A2A3_1" index="1" speed="13.89" length="172.80" shape="204.80,613.60 204.80,786.40"/>
        <lane id="A2A3_2" index="2" speed="13.89" length="172.80" shape="201.60,613.60 201.60,786.40"/>
    </edge>
    <edge id="A2B2" from="A2" to="B2" priority="-1">
        <lane id="A2B2_0" index="0" speed="13.89" length="172.80" shape="213.60,592.00 386.40,592.00"/>
        <lane id="A2B2_1" index="1" speed="13.89" length="172.80" shape="213.60,595.20 386.40,595.20"/>
        <lane id="A2B2_2" index="2" speed="13.89" length="172.80" shape="213.60,598.40 386.40,598.40"/>
    </edge>
    <edge id="A2left2" from="A2" to="left2" priority="-1">
        <lane id="A2left2_0" index="0" speed="13.89" length="186.40" shape="186.40,604.80 0.00,604.80"/>
        <lane id="A2left2_1" index="1" speed="13.89" length="186.40" shape="186.40,601.60 0.00,601.60"/>
    </edge>
    <edge id="A3A2" from="A3" to="A2" priority="-1">
        <lane id="A3A2_0" index="0" speed="13.89" length="172.80" shape="192.00,786.40 192.00,613.60"/>
        <lane id="A3A2_1" index="1" speed="13.89" length="172.80" shape="195.20,786.40 195.20,613.60"/>
        <lane id="A3A2_2" index="2" speed="13.89" length="172.80" shape="198.40,786.40 198.40,613.60"/>
    </edge>
    <edge id="A3B3" from="A3" to="B3" priority="-1">
        <lane id="A3B3_0" index="0" speed="13.89" length="172.80" shape="213.60,792.00 386.40,792.00"/>
        <lane id="A3B3_1" index="1" speed="13.89" length="172.80" shape="213.60,795.20 386.40,795.20"/>
        <lane id="A3B3_2" index="2" speed="13.89" length="172.80" shape="213.60,798.40 386.40,798.40"/>
    </edge>
    <edge id="A3left3" from="A3" to="left3" priority="-1">
        <lane id="A3left3_0" index="0" speed="13.89" length="186.40" shape="186.40,804.80 0.00,804.80"/>
        <lane id="A3left3_1" index="1" speed="13.89" length="186.40" shape="186.40,801.60 0.00,801.60"/>
    </edge>
    <edge id="A3top0" from="A3" to="top0" priority="-1">
        <lane id="A3top0_0" index="0" speed="13.89" length="186.40" shape="204.80,813.60 204.80,1000.00"/>
        <lane id="A3top0_1" index="1" speed="13.89" length="186.40" shape="201.60,813.60 201.60,1000.00"/>
    </edge>
    <edge id="B0A0" from="B0" to="A0" priority="-1">
        <lane id="B0A0_0" index="0" speed="13.89" length="172.80" shape="386.40,208.00 213.60,208.00"/>
        <lane id="B0A0_1" index="1" speed="13.89" length="172.80" shape="386.40,204.80 213.60,204.80"/>
        <lane id="B0A0_2" index="2" speed="13.89" length="172.80" shape="386.40,201.60 213.60,201.60"/>
    </edge>
    <edge id="B0B1" from="B0" to="B1" priority="-1">
        <lane id="B0B1_0" index="0" speed="13.89" length="172.80" shape="408.00,213.60 408.00,386.40"/>
        <lane id="B0B1_1" index="1" speed="13.89" length="172.80" shape="404.80,213.60 404.80,386.40"/>
        <lane id="B0B1_2" index="2" speed="13.89" length="172.80" shape="401.60,213.60 401.60,386.40"/>
    </edge>
    <edge id="B0C0" from="B0" to="C0" priority="-1">
        <lane id="B0C0_0" index="0" speed="13.89" length="172.80" shape="413.60,192.00 586.40,192.00"/>
        <lane id="B0C0_1" index="1" speed="13.89" length="172.80" shape="413.60,195.20 586.40,195.20"/>
        <lane id="B0C0_2" index="2" speed="13.89" length="172.80" shape="413.60,198.40 586.40,198.40"/>
    </edge>
    <edge id="B0bottom1" from="B0" to="bottom1" priority="-1">
        <lane id="B0bottom1_0" index="0" speed="13.89" length="186.40" shape="395.20,186.40 395.20,0.00"/>
        <lane id="B0bottom1_1" index="1" speed="13.89" length="186.40" shape="398.40,186.40 398.40,0.00"/>
    </edge>
    <edge id="B1A1" from="B1" to="A1" priority="-1">
        <lane id="B1A1_0" index="0" speed="13.89" length="172.80" shape="386.40,408.00 213.60,408.00"/>
        <lane id="B1A1_1" index="1" speed="13.89" length="172.80" shape="386.40,404.80 213.60,404.80"/>
        <lane id="B1A1_2" index="2" speed="13.89" length="172.80" shape="386.40,401.60 213.60,401.60"/>
    </edge>
    <edge id="B1B0" from="B1" to="B0" priority="-1">
        <lane id="B1B0_0" index="0" speed="13.89" length="172.80" shape="392.00,386.40 392.00,213.60"/>
        <lane id="B1B0_1" index="1" speed="13.89" length="172.80" shape="395.20,386.40 395.20,213.60"/>
        <lane id="B1B0_2" index="2" speed="13.89" length="172.80" shape="398.40,386.40 398.40,213.60"/>
    </edge>
    <edge id="B1B2" from="B1" to="B2" priority="-1">
        <lane id="B1B2_0" index="0" speed="13.89" length="172.80" shape="408.00,413.60 408.00,586.40"/>
        <lane id="B1B2_1" index="1" speed="13.89" length="172.80" shape="404.80,413.60 404.80,586.40"/>
        <lane id="B1B2_2" index="2" speed="13.89" length="172.80" shape="401.60,413.60 401.60,586.40"/>
    </edge>
    <edge id="B1C1" from="B1" to="C1" priority="-1">
        <lane id="B1C1_0" index="0" speed="13.89" length="172.80" shape="413.60,392.00 586.40,392.00"/>
        <lane id="B1C1_1" index="1" speed="13.89" length="172.80" shape="413.60,395.20 586.40,395.20"/>
        <lane id="B1C1_2" index="2" speed="13.89" length="172.80" shape="413.60,398.40 586.40,398.40"/>
    </edge>
    <edge id="B2A2" from="B2" to="A2" priority="-1">
        <lane id="B2A2_0" index="0" speed="13.89" length="172.80" shape="386.40,608.00 213.60,608.00"/>
        <lane id="B2A2_1" index="1" speed="13.89" length="172.80" shape="386.40,604.80 213.60,604.80"/>
        <lane id="B2A2_2" index="2" speed="13.89" length="172.80" shape="386.40,601.60 213.60,601.60"/>
    </edge>
    <edge id="B2B1" from="B2" to="B1" priority="-1">
        <lane id="B2B1_0" index="0" speed="13.89" length="172.80" shape="392.00,586.40 392.00,413.60"/>
        <lane id="B2B1_1" index="1" speed="13.89" length="172.80" shape="395.20,586.40 395.20,413.60"/>
        <lane id="B2B1_2" index="2" speed="13.89" length="172.80" shape="398.40,586.40 398.40,413.60"/>
    </edge>
    <edge id="B2B3" from="B2" to="B3" priority="-1">
        <lane id="B2B3_0" index="0" speed="13.89" length="172.80" shape="408.00,613.60 408.00,786.40"/>
        <lane id="B2B3_1" index="1" speed="13.89" length="172.80" shape="404.80,613.60 404.80,786.40"/>
        <lane id="B2B3_2" index="2" speed="13.89" length="172.80" shape="401.60,613.60 401.60,786.40"/>
    </edge>
    <edge id="B2C2" from="B2" to="C2" priority="-1">
        <lane id="B2C2_0" index="0" speed="13.89" length="172.80" shape="413.60,592.00 586.40,592.00"/>
        <lane id="B2C2_1" index="1" speed="13.89" length="172.80" shape="413.60,595.20 586.40,595.20"/>
        <lane id="B2C2_2" index="2" speed="13.89" length="172.80" shape="413.60,598.40 586.40,598.40"/>
    </edge>
    <edge id="B3A3" from="B3" to="A3" priority="-1">
        <lane id="B3A3_0" index="0" speed="13.89" length="172.80" shape="386.40,808.00 213.60,808.00"/>
        <lane id="B3A3_1" index="1" speed="13.89" length="172.80" shape="386.40,804.80 213.60,804.80"/>
        <lane id="B3A3_2" index="2" speed="13.89" length="172.80" shape="386.40,801.60 213.60,801.60"/>
    </edge>
    <edge id="B3B2" from="B3" to="B2" priority="-1">
        <lane id="B3B2_0" index="0" speed="13.89" length="172.80" shape="392.00,786.40 392.00,613.60"/>
        <lane id="B3B2_1" index="1" speed="13.89" length="172.80" shape="395.20,786.40 395.20,613.60"/>
        <lane id="B3B2_2" index="2" speed="13.89" length="172.80" shape="398.40,786.40 398.40,613.60"/>
    </edge>
    <edge id="B3C3" from="B3" to="C3" priority="-1">
        <lane id="B3C3_0" index="0" speed="13.89" length="172.80" shape="413.60,792.00 586.40,792.00"/>
        <lane id="B3C3_1" index="1" speed="13.89" length="172.80" shape="413.60,795.20 586.40,795.20"/>
        <lane id="B3C3_2" index="2" speed="13.89" length="172.80" shape="413.60,798.40 586.40,798.40"/>
    </edge>
    <edge id="B3top1" from="B3" to="top1" priority="-1">
        <lane id="B3top1_0" index="0" speed="13.89" length="186.40" shape="404.80,813.60 404.80,1000.00"/>
        <lane id="B3top1_1" index="1" speed="13.89" length="186.40" shape="401.60,813.60 401.60,1000.00"/>
    </edge>
    <edge id="C0B0" from="C0" to="B0" priority="-1">
        <lane id="C0B0_0" index="0" speed="13.89" length="172.80" shape="586.40,208.00 413.60,208.00"/>
        <lane id="C0B0_1" index="1" speed="13.89" length="172.80" shape="586.40,204.80 413.60,204.80"/>
        <lane id="C0B0_2" index="2" speed="13.89" length="172.80" shape="586.40,201.60 413.60,201.60"/>
    </edge>
    <edge id="C0C1" from="C0" to="C1" priority="-1">
        <lane id="C0C1_0" index="0" speed="13.89" length="172.80" shape="608.00,213.60 608.00,386.40"/>
        <lane id="C0C1_1" index="1" speed="13.89" length="172.80" shape="604.80,213.60 604.80,386.40"/>
        <lane id="C0C1_2" index="2" speed="13.89" length="172.80" shape="601.60,213.60 601.60,386.40"/>
    </edge>
    <edge id="C0D0" from="C0" to="D0" priority="-1">
        <lane id="C0D0_0" index="0" speed="13.89" length="172.80" shape="613.60,192.00 786.40,192.00"/>
        <lane id="C0D0_1" index="1" speed="13.89" length="172.80" shape="613.60,195.20 786.40,195.20"/>
        <lane id="C0D0_2" index="2" speed="13.89" length="172.80" shape="613.60,198.40 786.40,198.40"/>
    </edge>
    <edge id="C0bottom2" from="C0" to="bottom2" priority="-1">
        <lane id="C0bottom2_0" index="0" speed="13.89" length="186.40" shape="595.20,186.40 595.20,0.00"/>
        <lane id="C0bottom2_1" index="1" speed="13.89" length="186.40" shape="598.40,186.40 598.40,0.00"/>
    </edge>
    <edge id="C1B1" from="C1" to="B1" priority="-1">
        <lane id="C1B1_0" index="0" speed="13.89" length="172.80" shape="586.40,408.00 413.60,408.00"/>
        <lane id="C1B1_1" index="1" speed="13.89" length="172.80" shape="586.40,404.80 413.60,404.80"/>
        <lane id="C1B1_2" index="2" speed="13.89" length="172.80" shape="586.40,401.60 413.60,401.60"/>
    </edge>
    <edge id="C1C0" from="C1" to="C0" priority="-1">
        <lane id="C1C0_0" index="0" speed="13.89" length="172.80" shape="592.00,386.40 592.00,213.60"/>
        <lane id="C1C0_1" index="1" speed="13.89" length="172.80" shape="595.20,386.40 595.20,213.60"/>
        <lane id="C1C0_2" index="2" speed="13.89" length="172.80" shape="598.40,386.40 598.40,213.60"/>
    </edge>
    <edge id="C1C2" from="C1" to="C2" priority="-1">
        <lane id="C1C2_0" index="0" speed="13.89" length="172.80" shape="608.00,413.60 608.00,586.40"/>
        <lane id="C1C2_1" index="1" speed="13.89" length="172.80" shape="604.80,413.60 604.80,586.40"/>
        <lane id="C1C2_2" index="2" speed="13.89" length="172.80" shape="601.60,413.60 601.60,586.40"/>
    </edge>
    <edge id="C1D1" from="C1" to="D1" priority="-1">
        <lane id="C1D1_0" index="0" speed="13.89" length="172.80" shape="613.60,392.00 786.40,392.00"/>
        <lane id="C1D1_1" index="1" speed="13.89" length="172.80" shape="613.60,395.20 786.40,395.20"/>
        <lane id="C1D1_2" index="2" speed="13.89" length="172.80" shape="613.60,398.40 786.40,398.40"/>
    </edge>
    <edge id="C2B2" from="C2" to="B2" priority="-1">
        <lane id="C2B2_0" index="0" speed="13.89" length="172.80" shape="586.40,608.00 413.60,608.00"/>
        <lane id="C2B2_1" index="1" speed="13.89" length="172.80" shape="586.40,604.80 413.60,604.80"/>
        <lane id="C2B2_2" index="2" speed="13.89" length="172.80" shape="586.40,601.60 413.60,601.60"/>
    </edge>
    <edge id="C2C1" from="C2" to="C1" priority="-1">
        <lane id="C2C1_0" index="0" speed="13.89" length="172.80" shape="592.00,586.40 592.00,413.60"/>
        <lane id="C2C1_1" index="1" speed="13.89" length="172.80" shape="595.20,586.40 595.20,413.60"/>
        <lane id="C2C1_2" index="2" speed="13.89" length="172.80" shape="598.40,586.40 598.40,413.60"/>
    </edge>
    <edge id="C2C3" from="C2" to="C3" priority="-1">
        <lane id="C2C3_0" index="0" speed="13.89" length="172.80" shape="608.00,613.60 608.00,786.40"/>
        <lane id="C2C3_1" index="1" speed="13.89" length="172.80" shape="604.80,613.60 604.80,786.40"/>
        <lane id="C2C3_2" index="2" speed="13.89" length="172.80" shape="601.60,613.60 601.60,786.40"/>
    </edge>
    <edge id="C2D2" from="C2" to="D2" priority="-1">
        <lane id="C2D2_0" index="0" speed="13.89" length="172.80" shape="613.60,592.00 786.40,592.00"/>
        <lane id="C2D2_1" index="1" speed="13.89" length="172.80" shape="613.60,595.20 786.40,595.20"/>
        <lane id="C2D2_2" index="2" speed="13.89" length="172.80" shape="613.60,598.40 786.40,598.40"/>
    </edge>
    <edge id="C3B3" from="C3" to="B3" priority="-1">
        <lane id="C3B3_0" index="0" speed="13.89" length="172.80" shape="586.40,808.00 413.60,808.00"/>
        <lane id="C3B3_1" index="1" speed="13.89" length="172.80" shape="586.40,804.80 413.60,804.80"/>
        <lane id="C3B3_2" index="2" speed="13.89" length="172.80" shape="586.40,801.60 413.60,801.60"/>
    </edge>
    <edge id="C3C2" from="C3" to="C2" priority="-1">
        <lane id="C3C2_0" index="0" speed="13.89" length="172.80" shape="592.00,786.40 592.00,613.60"/>
        <lane id="C3C2_1" index="1" speed="13.89" length="172.80" shape="595.20,786.40 595.20,613.60"/>
        <lane id="C3C2_2" index="2" speed="13.89" length="172.80" shape="598.40,786.40 598.40,613.60"/>
    </edge>
    <edge id="C3D3" from="C3" to="D3" priority="-1">
        <lane id="C3D3_0" index="0" speed="13.89" length="172.80" shape="613.60,792.00 786.40,792.00"/>
        <lane id="C3D3_1" index="1" speed="13.89" length="172.80" shape="613.60,795.20 786.40,795.20"/>
        <lane id="C3D3_2" index="2" speed="13.89" length="172.80" shape="613.60,798.40 786.40,798.40"/>
    </edge>
    <edge id="C3top2" from="C3" to="top2" priority="-1">
        <lane id="C3top2_0" index="0" speed="13.89" length="186.40" shape="604.80,813.60 604.80,1000.00"/>
        <lane id="C3top2_1" index="1" speed="13.89" length="186.40" shape="601.60,813.60 601.60,1000.00"/>
    </edge>
    <edge id="D0C0" from="D0" to="C0" priority="-1">
        <lane id="D0C0_0" index="0" speed="13.89" length="172.80" shape="786.40,208.00 613.60,208.00"/>
        <lane id="D0C0_1" index="1" speed="13.89" length="172.80" shape="786.40,204.80 613.60,204.80"/>
        <lane id="D0C0_2" index="2" speed="13.89" length="172.80" shape="786.40,201.60 613.60,201.60"/>
    </edge>
    <edge id="D0D1" from="D0" to="D1" priority="-1">
        <lane id="D0D1_0" index="0" speed="13.89" length="172.80" shape="808.00,213.60 808.00,386.40"/>
        <lane id="D0D1_1" index="1" speed="13.89" length="172.80" shape="804.80,213.60 804.80,386.40"/>
        <lane id="D0D1_2" index="2" speed="13.89" length="172.80" shape="801.60,213.60 801.60,386.40"/>
    </edge>
    <edge id="D0bottom3" from="D0" to="bottom3" priority="-1">
        <lane id="D0bottom3_0" index="0" speed="13.89" length="186.40" shape="795.20,186.40 795.20,0.00"/>
        <lane id="D0bottom3_1" index="1" speed="13.89" length="186.40" shape="798.40,186.40 798.40,0.00"/>
    </edge>
    <edge id="D0right0" from="D0" to="right0" priority="-1">
        <lane id="D0right0_0" index="0" speed="13.89" length="186.40" shape="813.60,195.20 1000.00,195.20"/>
        <lane id="D0right0_1" index="1" speed="13.89" length="186.40" shape="813.60,198.40 1000.00,198.40"/>
    </edge>
    <edge id="D1C1" from="D1" to="C1" priority="-1">
        <lane id="D1C1_0" index="0" speed="13.89" length="172.80" shape="786.40,408.00 613.60,408.00"/>
        <lane id="D1C1_1" index="1" speed="13.89" length="172.80" shape="786.40,404.80 613.60,404.80"/>
        <lane id="D1C1_2" index="2" speed="13.89" length="172.80" shape="786.40,401.60 613.60,401.60"/>
    </edge>
    <edge id="D1D0" from="D1" to="D0" priority="-1">
        <lane id="D1D0_0" index="0" speed="13.89" length="172.80" shape="792.00,386.40 792.00,213.60"/>
        <lane id="D1D0_1" index="1" speed="13.89" length="172.80" shape="795.20,386.40 795.20,213.60"/>
        <lane id="D1D0_2" index="2" speed="13.89" length="172.80" shape="798.40,386.40 798.40,213.60"/>
    </edge>
    <edge id="D1D2" from="D1" to="D2" priority="-1">
        <lane id="D1D2_0" index="0" speed="13.89" length="172.80" shape="808.00,413.60 808.00,586.40"/>
        <lane id="D1D2_1" index="1" speed="13.89" length="172.80" shape="804.80,413.60 804.80,586.40"/>
        <lane id="D1D2_2" index="2" speed="13.89" length="172.80" shape="801.60,413.60 801.60,586.40"/>
    </edge>
    <edge id="D1right1" from="D1" to="right1" priority="-1">
        <lane id="D1right1_0" index="0" speed="13.89" length="186.40" shape="813.60,395.20 1000.00,395.20"/>
        <lane id="D1right1_1" index="1" speed="13.89" length="186.40" shape="813.60,398.40 1000.00,398.40"/>
    </edge>
    <edge id="D2C2" from="D2" to="C2" priority="-1">
        <lane id="D2C2_0" index="0" speed="13.89" length="172.80" shape="786.40,608.00 613.60,608.00"/>
        <lane id="D2C2_1" index="1" speed="13.89" length="172.80" shape="786.40,604.80 613.60,604.80"/>
        <lane id="D2C2_2" index="2" speed="13.89" length="172.80" shape="786.40,601.60 613.60,601.60"/>
    </edge>
    <edge id="D2D1" from="D2" to="D1" priority="-1">
        <lane id="D2D1_0" index="0" speed="13.89" length="172.80" shape="792.00,586.40 792.00,413.60"/>
        <lane id="D2D1_1" index="1" speed="13.89" length="172.80" shape="795.20,586.40 795.20,413.60"/>
        <lane id="D2D1_2" index="2" speed="13.89" length="172.80" shape="798.40,586.40 798.40,413.60"/>
    </edge>
    <edge id="D2D3" from="D2" to="D3" priority="-1">
        <lane id="D2D3_0" index="0" speed="13.89" length="172.80" shape="808.00,613.60 808.00,786.40"/>
        <lane id="D2D3_1" index="1" speed="13.89" length="172.80" shape="804.80,613.60 804.80,786.40"/>
        <lane id="D2D3_2" index="2" speed="13.89" length="172.80" shape="801.60,613.60 801.60,786.40"/>
    </edge>
    <edge id="D2right2" from="D2" to="right2" priority="-1">
        <lane id="D2right2_0" index="0" speed="13.89" length="186.40" shape="813.60,595.20 1000.00,595.20"/>
        <lane id="D2right2_1" index="1" speed="13.89" length="186.40" shape="813.60,598.40 1000.00,598.40"/>
    </edge>
    <edge id="D3C3" from="D3" to="C3" priority="-1">
        <lane id="D3C3_0" index="0" speed="13.89" length="172.80" shape="786.40,808.00 613.60,808.00"/>
        <lane id="D3C3_1" index="1" speed="13.89" length="172.80" shape="786.40,804.80 613.60,804.80"/>
        <lane id="D3C3_2" index="2" speed="13.89" length="172.80" shape="786.40,801.60 613.60,801.60"/>
    </edge>
    <edge id="D3D2" from="D3" to="D2" priority="-1">
        <lane id="D3D2_0" index="0" speed="13.89" length="172.80" shape="792.00,786.40 792.00,613.60"/>
        <lane id="D3D2_1" index="1" speed="13.89" length="172.80" shape="795.20,786.40 795.20,613.60"/>
        <lane id="D3D2_2" index="2" speed="13.89" length="172.80" shape="798.40,786.40 798.40,613.60"/>
    </edge>
    <edge id="D3right3" from="D3" to="right3" priority="-1">
        <lane id="D3right3_0" index="0" speed="13.89" length="186.40" shape="813.60,795.20 1000.00,795.20"/>
        <lane id="D3right3_1" index="1" speed="13.89" length="186.40" shape="813.60,798.40 1000.00,798.40"/>
    </edge>
    <edge id="D3top3" from="D3" to="top3" priority="-1">
        <lane id="D3top3_0" index="0" speed="13.89" length="186.40" shape="804.80,813.60 804.80,1000.00"/>
        <lane id="D3top3_1" index="1" speed="13.89" length="186.40" shape="801.60,813.60 801.60,1000.00"/>
    </edge>
    <edge id="bottom0A0" from="bottom0" to="A0" priority="-1">
        <lane id="bottom0A0_0" index="0" speed="13.89" length="186.40" shape="208.00,0.00 208.00,186.40"/>
        <lane id="bottom0A0_1" index="1" speed="13.89" length="186.40" shape="204.80,0.00 204.80,186.40"/>
        <lane id="bottom0A0_2" index="2" speed="13.89" length="186.40" shape="201.60,0.00 201.60,186.40"/>
    </edge>
    <edge id="bottom1B0" from="bottom1" to="B0" priority="-1">
        <lane id="bottom1B0_0" index="0" speed="13.89" length="186.40" shape="408.00,0.00 408.00,186.40"/>
        <lane id="bottom1B0_1" index="1" speed="13.89" length="186.40" shape="404.80,0.00 404.80,186.40"/>
        <lane id="bottom1B0_2" index="2" speed="13.89" length="186.40" shape="401.60,0.00 401.60,186.40"/>
    </edge>
    <edge id="bottom2C0" from="bottom2" to="C0" priority="-1">
        <lane id="bottom2C0_0" index="0" speed="13.89" length="186.40" shape="608.00,0.00 608.00,186.40"/>
        <lane id="bottom2C0_1" index="1" speed="13.89" length="186.40" shape="604.80,0.00 604.80,186.40"/>
        <lane id="bottom2C0_2" index="2" speed="13.89" length="186.40" shape="601.60,0.00 601.60,186.40"/>
    </edge>
    <edge id="bottom3D0" from="bottom3" to="D0" priority="-1">
        <lane id="bottom3D0_0" index="0" speed="13.89" length="186.40" shape="808.00,0.00 808.00,186.40"/>
        <lane id="bottom3D0_1" index="1" speed="13.89" length="186.40" shape="804.80,0.00 804.80,186.40"/>
        <lane id="bottom3D0_2" index="2" speed="13.89" length="186.40" shape="801.60,0.00 801.60,186.40"/>
    </edge>
    <edge id="left0A0" from="left0" to="A0" priority="-1">
        <lane id="left0A0_0" index="0" speed="13.89" length="186.40" shape="0.00,192.00 186.40,192.00"/>
        <lane id="left0A0_1" index="1" speed="13.89" length="186.40" shape="0.00,195.20 186.40,195.20"/>
        <lane id="left0A0_2" index="2" speed="13.89" length="186.40" shape="0.00,198.40 186.40,198.40"/>
    </edge>
    <edge id="left1A1" from="left1" to="A1" priority="-1">
        <lane id="left1A1_0" index="0" speed="13.89" length="186.40" shape="0.00,392.00 186.40,392.00"/>
        <lane id="left1A1_1" index="1" speed="13.89" length="186.40" shape="0.00,395.20 186.40,395.20"/>
        <lane id="left1A1_2" index="2" speed="13.89" length="186.40" shape="0.00,398.40 186.40,398.40"/>
    </edge>
    <edge id="left2A2" from="left2" to="A2" priority="-1">
        <lane id="left2A2_0" index="0" speed="13.89" length="186.40" shape="0.00,592.00 186.40,592.00"/>
        <lane id="left2A2_1" index="1" speed="13.89" length="186.40" shape="0.00,595.20 186.40,595.20"/>
        <lane id="left2A2_2" index="2" speed="13.89" length="186.40" shape="0.00,598.40 186.40,598.40"/>
    </edge>
    <edge id="left3A3" from="left3" to="A3" priority="-1">
        <lane id="left3A3_0" index="0" speed="13.89" length="186.40" shape="0.00,792.00 186.40,792.00"/>
        <lane id="left3A3_1" index="1" speed="13.89" length="186.40" shape="0.00,795.20 186.40,795.20"/>
        <lane id="left3A3_2" index="2" speed="13.89" length="186.40" shape="0.00,798.40 186.40,798.40"/>
    </edge>
    <edge id="right0D0" from="right0" to="D0" priority="-1">
        <lane id="right0D0_0" index="0" speed="13.89" length="186.40" shape="1000.00,208.00 813.60,208.00"/>
        <lane id="right0D0_1" index="1" speed="13.89" length="186.40" shape="1000.00,204.80 813.60,204.80"/>
        <lane id="right0D0_2" index="2" speed="13.89" length="186.40" shape="1000.00,201.60 813.60,201.60"/>
    </edge>
    <edge id="right1D1" from="right1" to="D1" priority="-1">
        <lane id="right1D1_0" index="0" speed="13.89" length="186.40" shape="1000.00,408.00 813.60,408.00"/>
        <lane id="right1D1_1" index="1" speed="13.89" length="186.40" shape="1000.00,404.80 813.60,404.80"/>
        <lane id="right1D1_2" index="2" speed="13.89" length="186.40" shape="1000.00,401.60 813.60,401.60"/>
    </edge>
    <edge id="right2D2" from="right2" to="D2" priority="-1">
        <lane id="right2D2_0" index="0" speed="13.89" length="186.40" shape="1000.00,608.00 813.60,608.00"/>
        <lane id="right2D2_1" index="1" speed="13.89" length="186.40" shape="1000.00,604.80 813.60,604.80"/>
        <lane id="right2D2_2" index="2" speed="13.89" length="186.40" shape="1000.00,601.60 813.60,601.60"/>
    </edge>
    <edge id="right3D3" from="right3" to="D3" priority="-1">
        <lane id="right3D3_0" index="0" speed="13.89" length="186.40" shape="1000.00,808.00 813.60,808.00"/>
        <lane id="right3D3_1" index="1" speed="13.89" length="186.40" shape="1000.00,804.80 813.60,804.80"/>
        <lane id="right3D3_2" index="2" speed="13.89" length="186.40" shape="1000.00,801.60 813.60,801.60"/>
    </edge>
    <edge id="top0A3" from="top0" to="A3" priority="-1">
        <lane id="top0A3_0" index="0" speed="13.89" length="186.40" shape="192.00,1000.00 192.00,813.60"/>
        <lane id="top0A3_1" index="1" speed="13.89" length="186.40" shape="195.20,1000.00 195.20,813.60"/>
        <lane id="top0A3_2" index="2" speed="13.89" length="186.40" shape="198.40,1000.00 198.40,813.60"/>
    </edge>
    <edge id="top1B3" from="top1" to="B3" priority="-1">
        <lane id="top1B3_0" index="0" speed="13.89" length="186.40" shape="392.00,1000.00 392.00,813.60"/>
        <lane id="top1B3_1" index="1" speed="13.89" length="186.40" shape="395.20,1000.00 395.20,813.60"/>
        <lane id="top1B3_2" index="2" speed="13.89" length="186.40" shape="398.40,1000.00 398.40,813.60"/>
    </edge>
    <edge id="top2C3" from="top2" to="C3" priority="-1">
        <lane id="top2C3_0" index="0" speed="13.89" length="186.40" shape="592.00,1000.00 592.00,813.60"/>
        <lane id="top2C3_1" index="1" speed="13.89" length="186.40" shape="595.20,1000.00 595.20,813.60"/>
        <lane id="top2C3_2" index="2" speed="13.89" length="186.40" shape="598.40,1000.00 598.40,813.60"/>
    </edge>
    <edge id="top3D3" from="top3" to="D3" priority="-1">
        <lane id="top3D3_0" index="0" speed="13.89" length="186.40" shape="792.00,1000.00 792.00,813.60"/>
        <lane id="top3D3_1" index="1" speed="13.89" length="186.40" shape="795.20,1000.00 795.20,813.60"/>
        <lane id="top3D3_2" index="2" speed="13.89" length="186.40" shape="798.40,1000.00 798.40,813.60"/>
    </edge>

    <tlLogic id="A0" type="static" programID="0" offset="0">
        <phase duration="33" state="GGGgrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyygrrrryyyygrrrrr"/>
        <phase duration="6"  state="rrrGrrrrrrrrGrrrrr"/>
        <phase duration="3"  state="rrryrrrrrrrryrrrrr"/>
        <phase duration="33" state="rrrrGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrryyygrrrrryyyyg"/>
        <phase duration="6"  state="rrrrrrrGrrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrryrrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="A1" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGGgrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyyyyrrrryyyyyrrrrr"/>
        <phase duration="37" state="rrrrrGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyygrrrrryyyyg"/>
        <phase duration="6"  state="rrrrrrrrGrrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrryrrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="A2" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGGgrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyyyyrrrryyyyyrrrrr"/>
        <phase duration="37" state="rrrrrGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyygrrrrryyyyg"/>
        <phase duration="6"  state="rrrrrrrrGrrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrryrrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="A3" type="static" programID="0" offset="0">
        <phase duration="33" state="GGGGgrrrrGGGgrrrrr"/>
        <phase duration="3"  state="yyyygrrrryyygrrrrr"/>
        <phase duration="6"  state="rrrrGrrrrrrrGrrrrr"/>
        <phase duration="3"  state="rrrryrrrrrrryrrrrr"/>
        <phase duration="33" state="rrrrrGGGgrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyygrrrryyyyg"/>
        <phase duration="6"  state="rrrrrrrrGrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrryrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="B0" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGgrrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyygrrrrryyyygrrrrr"/>
        <phase duration="6"  state="rrrGrrrrrrrrrGrrrrr"/>
        <phase duration="3"  state="rrryrrrrrrrrryrrrrr"/>
        <phase duration="37" state="rrrrGGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrryyyyyrrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="B1" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGGgrrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyyyyrrrrryyyyyrrrrr"/>
        <phase duration="42" state="rrrrrGGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyyyyrrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="B2" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGGgrrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyyyyrrrrryyyyyrrrrr"/>
        <phase duration="42" state="rrrrrGGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyyyyrrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="B3" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGGgrrrrrGGGgrrrrr"/>
        <phase duration="3"  state="yyyygrrrrryyygrrrrr"/>
        <phase duration="6"  state="rrrrGrrrrrrrrGrrrrr"/>
        <phase duration="3"  state="rrrryrrrrrrrryrrrrr"/>
        <phase duration="37" state="rrrrrGGGGgrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyyyyrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="C0" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGgrrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyygrrrrryyyygrrrrr"/>
        <phase duration="6"  state="rrrGrrrrrrrrrGrrrrr"/>
        <phase duration="3"  state="rrryrrrrrrrrryrrrrr"/>
        <phase duration="37" state="rrrrGGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrryyyyyrrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="C1" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGGgrrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyyyyrrrrryyyyyrrrrr"/>
        <phase duration="42" state="rrrrrGGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyyyyrrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="C2" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGGgrrrrrGGGGgrrrrr"/>
        <phase duration="3"  state="yyyyyrrrrryyyyyrrrrr"/>
        <phase duration="42" state="rrrrrGGGGgrrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyyyyrrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="C3" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGGgrrrrrGGGgrrrrr"/>
        <phase duration="3"  state="yyyygrrrrryyygrrrrr"/>
        <phase duration="6"  state="rrrrGrrrrrrrrGrrrrr"/>
        <phase duration="3"  state="rrrryrrrrrrrryrrrrr"/>
        <phase duration="37" state="rrrrrGGGGgrrrrGGGGg"/>
        <phase duration="3"  state="rrrrryyyyyrrrryyyyy"/>
    </tlLogic>
    <tlLogic id="D0" type="static" programID="0" offset="0">
        <phase duration="33" state="GGGgrrrrrGGGGgrrrr"/>
        <phase duration="3"  state="yyygrrrrryyyygrrrr"/>
        <phase duration="6"  state="rrrGrrrrrrrrrGrrrr"/>
        <phase duration="3"  state="rrryrrrrrrrrryrrrr"/>
        <phase duration="33" state="rrrrGGGGgrrrrrGGGg"/>
        <phase duration="3"  state="rrrryyyygrrrrryyyg"/>
        <phase duration="6"  state="rrrrrrrrGrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrryrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="D1" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGGgrrrrrGGGGgrrrr"/>
        <phase duration="3"  state="yyyyyrrrrryyyyyrrrr"/>
        <phase duration="37" state="rrrrrGGGGgrrrrrGGGg"/>
        <phase duration="3"  state="rrrrryyyygrrrrryyyg"/>
        <phase duration="6"  state="rrrrrrrrrGrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrrryrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="D2" type="static" programID="0" offset="0">
        <phase duration="38" state="GGGGgrrrrrGGGGgrrrr"/>
        <phase duration="3"  state="yyyyyrrrrryyyyyrrrr"/>
        <phase duration="37" state="rrrrrGGGGgrrrrrGGGg"/>
        <phase duration="3"  state="rrrrryyyygrrrrryyyg"/>
        <phase duration="6"  state="rrrrrrrrrGrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrrryrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="D3" type="static" programID="0" offset="0">
        <phase duration="33" state="GGGGgrrrrrGGGgrrrr"/>
        <phase duration="3"  state="yyyygrrrrryyygrrrr"/>
        <phase duration="6"  state="rrrrGrrrrrrrrGrrrr"/>
        <phase duration="3"  state="rrrryrrrrrrrryrrrr"/>
        <phase duration="33" state="rrrrrGGGGgrrrrGGGg"/>
        <phase duration="3"  state="rrrrryyyygrrrryyyg"/>
        <phase duration="6"  state="rrrrrrrrrGrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrrryrrrrrrry"/>
    </tlLogic>

    <junction id="A0" type="traffic_light" x="200.00" y="200.00" incLanes="A1A0_0 A1A0_1 A1A0_2 B0A0_0 B0A0_1 B0A0_2 bottom0A0_0 bottom0A0_1 bottom0A0_2 left0A0_0 left0A0_1 left0A0_2" intLanes=":A0_0_0 :A0_1_0 :A0_1_1 :A0_18_0 :A0_4_0 :A0_5_0 :A0_5_1 :A0_19_0 :A0_8_0 :A0_9_0 :A0_9_1 :A0_9_2 :A0_20_0 :A0_13_0 :A0_14_0 :A0_14_1 :A0_14_2 :A0_21_0" shape="190.40,213.60 209.60,213.60 210.04,211.38 210.60,210.60 211.38,210.04 212.38,209.71 213.60,209.60 213.60,190.40 211.38,189.96 210.60,189.40 210.04,188.62 209.71,187.62 209.60,186.40 193.60,186.40 192.80,188.62 191.80,189.40 190.40,189.96 188.60,190.29 186.40,190.40 186.40,206.40 188.62,207.20 189.40,208.20 189.96,209.60 190.29,211.40">
        <request index="0"  response="000000000000000000" foes="000000000001100000" cont="0"/>
        <request index="1"  response="100000000000000000" foes="111111000011100000" cont="0"/>
        <request index="2"  response="100000000010000000" foes="111111000011100000" cont="0"/>
        <request index="3"  response="100000111010000000" foes="111100111011100000" cont="1"/>
        <request index="4"  response="000000111000000000" foes="000000111000000000" cont="0"/>
        <request index="5"  response="000001111000001111" foes="100001111000001111" cont="0"/>
        <request index="6"  response="000001111000001111" foes="100001111000001111" cont="0"/>
        <request index="7"  response="011101111000001110" foes="011101111000001110" cont="1"/>
        <request index="8"  response="000000000000000000" foes="011100000000000000" cont="0"/>
        <request index="9"  response="000000000010000000" foes="111100000011111000" cont="0"/>
        <request index="10" response="000000000010000000" foes="111100000011111000" cont="0"/>
        <request index="11" response="100000000010000000" foes="111100000011111000" cont="0"/>
        <request index="12" response="100000000010000110" foes="111100000011100110" cont="1"/>
        <request index="13" response="000000000000000110" foes="000000000000000110" cont="0"/>
        <request index="14" response="000001111100001110" foes="000001111110001110" cont="0"/>
        <request index="15" response="000001111100001110" foes="000001111110001110" cont="0"/>
        <request index="16" response="000001111100001110" foes="000001111110001110" cont="0"/>
        <request index="17" response="000001111001101110" foes="000001111001101110" cont="1"/>
    </junction>
    <junction id="A1" type="traffic_light" x="200.00" y="400.00" incLanes="A2A1_0 A2A1_1 A2A1_2 B1A1_0 B1A1_1 B1A1_2 A0A1_0 A0A1_1 A0A1_2 left1A1_0 left1A1_1 left1A1_2" intLanes=":A1_0_0 :A1_1_0 :A1_1_1 :A1_1_2 :A1_19_0 :A1_5_0 :A1_6_0 :A1_6_1 :A1_20_0 :A1_9_0 :A1_10_0 :A1_10_1 :A1_10_2 :A1_21_0 :A1_14_0 :A1_15_0 :A1_15_1 :A1_15_2 :A1_22_0" shape="190.40,413.60 209.60,413.60 210.04,411.38 210.60,410.60 211.38,410.04 212.38,409.71 213.60,409.60 213.60,390.40 211.38,389.96 210.60,389.40 210.04,388.62 209.71,387.62 209.60,386.40 190.40,386.40 189.96,388.62 189.40,389.40 188.62,389.96 187.62,390.29 186.40,390.40 186.40,406.40 188.62,407.20 189.40,408.20 189.96,409.60 190.29,411.40">
        <request index="0"  response="0000000000000000000" foes="0000000000011000000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111110000111000000" cont="0"/>
        <request index="2"  response="1000000000000000000" foes="1111110000111000000" cont="0"/>
        <request index="3"  response="1000000000100000000" foes="1111110000111000000" cont="0"/>
        <request index="4"  response="1000001110100000000" foes="1111001110111000000" cont="1"/>
        <request index="5"  response="0000001110000000000" foes="0000001110000000000" cont="0"/>
        <request index="6"  response="0000011110000011111" foes="1000011110000011111" cont="0"/>
        <request index="7"  response="0000011110000011111" foes="1000011110000011111" cont="0"/>
        <request index="8"  response="0111011110000011110" foes="0111011110000011110" cont="1"/>
        <request index="9"  response="0000000000000000000" foes="0111000000000000000" cont="0"/>
        <request index="10" response="0000000000100000000" foes="1111000000111110000" cont="0"/>
        <request index="11" response="0000000000100000000" foes="1111000000111110000" cont="0"/>
        <request index="12" response="1000000000100000000" foes="1111000000111110000" cont="0"/>
        <request index="13" response="1000000000100001110" foes="1111000000111001110" cont="1"/>
        <request index="14" response="0000000000000001110" foes="0000000000000001110" cont="0"/>
        <request index="15" response="0000011111000011110" foes="0000011111100011110" cont="0"/>
        <request index="16" response="0000011111000011110" foes="0000011111100011110" cont="0"/>
        <request index="17" response="0000011111000011110" foes="0000011111100011110" cont="0"/>
        <request index="18" response="0000011110011011110" foes="0000011110011011110" cont="1"/>
    </junction>
    <junction id="A2" type="traffic_light" x="200.00" y="600.00" incLanes="A3A2_0 A3A2_1 A3A2_2 B2A2_0 B2A2_1 B2A2_2 A1A2_0 A1A2_1 A1A2_2 left2A2_0 left2A2_1 left2A2_2" intLanes=":A2_0_0 :A2_1_0 :A2_1_1 :A2_1_2 :A2_19_0 :A2_5_0 :A2_6_0 :A2_6_1 :A2_20_0 :A2_9_0 :A2_10_0 :A2_10_1 :A2_10_2 :A2_21_0 :A2_14_0 :A2_15_0 :A2_15_1 :A2_15_2 :A2_22_0" shape="190.40,613.60 209.60,613.60 210.04,611.38 210.60,610.60 211.38,610.04 212.38,609.71 213.60,609.60 213.60,590.40 211.38,589.96 210.60,589.40 210.04,588.62 209.71,587.62 209.60,586.40 190.40,586.40 189.96,588.62 189.40,589.40 188.62,589.96 187.62,590.29 186.40,590.40 186.40,606.40 188.62,607.20 189.40,608.20 189.96,609.60 190.29,611.40">
        <request index="0"  response="0000000000000000000" foes="0000000000011000000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111110000111000000" cont="0"/>
        <request index="2"  response="1000000000000000000" foes="1111110000111000000" cont="0"/>
        <request index="3"  response="1000000000100000000" foes="1111110000111000000" cont="0"/>
        <request index="4"  response="1000001110100000000" foes="1111001110111000000" cont="1"/>
        <request index="5"  response="0000001110000000000" foes="0000001110000000000" cont="0"/>
        <request index="6"  response="0000011110000011111" foes="1000011110000011111" cont="0"/>
        <request index="7"  response="0000011110000011111" foes="1000011110000011111" cont="0"/>
        <request index="8"  response="0111011110000011110" foes="0111011110000011110" cont="1"/>
        <request index="9"  response="0000000000000000000" foes="0111000000000000000" cont="0"/>
        <request index="10" response="0000000000100000000" foes="1111000000111110000" cont="0"/>
        <request index="11" response="0000000000100000000" foes="1111000000111110000" cont="0"/>
        <request index="12" response="1000000000100000000" foes="1111000000111110000" cont="0"/>
        <request index="13" response="1000000000100001110" foes="1111000000111001110" cont="1"/>
        <request index="14" response="0000000000000001110" foes="0000000000000001110" cont="0"/>
        <request index="15" response="0000011111000011110" foes="0000011111100011110" cont="0"/>
        <request index="16" response="0000011111000011110" foes="0000011111100011110" cont="0"/>
        <request index="17" response="0000011111000011110" foes="0000011111100011110" cont="0"/>
        <request index="18" response="0000011110011011110" foes="0000011110011011110" cont="1"/>
    </junction>
    <junction id="A3" type="traffic_light" x="200.00" y="800.00" incLanes="top0A3_0 top0A3_1 top0A3_2 B3A3_0 B3A3_1 B3A3_2 A2A3_0 A2A3_1 A2A3_2 left3A3_0 left3A3_1 left3A3_2" intLanes=":A3_0_0 :A3_1_0 :A3_1_1 :A3_1_2 :A3_18_0 :A3_5_0 :A3_6_0 :A3_6_1 :A3_19_0 :A3_9_0 :A3_10_0 :A3_10_1 :A3_20_0 :A3_13_0 :A3_14_0 :A3_14_1 :A3_14_2 :A3_21_0" shape="190.40,813.60 206.40,813.60 207.20,811.38 208.20,810.60 209.60,810.04 211.40,809.71 213.60,809.60 213.60,790.40 211.38,789.96 210.60,789.40 210.04,788.62 209.71,787.62 209.60,786.40 190.40,786.40 189.96,788.62 189.40,789.40 188.62,789.96 187.62,790.29 186.40,790.40 186.40,806.40 188.62,807.20 189.40,808.20 189.96,809.60 190.29,811.40">
        <request index="0"  response="000000000000000000" foes="000000000011000000" cont="0"/>
        <request index="1"  response="100000000000000000" foes="111111000111000000" cont="0"/>
        <request index="2"  response="100000000000000000" foes="111111000111000000" cont="0"/>
        <request index="3"  response="100000000100000000" foes="111111000111000000" cont="0"/>
        <request index="4"  response="100000110100000000" foes="111100110111000000" cont="1"/>
        <request index="5"  response="000000110000000000" foes="000000110000000000" cont="0"/>
        <request index="6"  response="000001110000011111" foes="100001110000011111" cont="0"/>
        <request index="7"  response="000001110000011111" foes="100001110000011111" cont="0"/>
        <request index="8"  response="011101110000011110" foes="011101110000011110" cont="1"/>
        <request index="9"  response="000000000000000000" foes="011100000000000000" cont="0"/>
        <request index="10" response="000000000100000000" foes="111100000111110000" cont="0"/>
        <request index="11" response="100000000100000000" foes="111100000111110000" cont="0"/>
        <request index="12" response="100000000100001110" foes="111100000111001110" cont="1"/>
        <request index="13" response="000000000000001110" foes="000000000000001110" cont="0"/>
        <request index="14" response="000001111000011110" foes="000001111100011110" cont="0"/>
        <request index="15" response="000001111000011110" foes="000001111100011110" cont="0"/>
        <request index="16" response="000001111000011110" foes="000001111100011110" cont="0"/>
        <request index="17" response="000001110011011110" foes="000001110011011110" cont="1"/>
    </junction>
    <junction id="B0" type="traffic_light" x="400.00" y="200.00" incLanes="B1B0_0 B1B0_1 B1B0_2 C0B0_0 C0B0_1 C0B0_2 bottom1B0_0 bottom1B0_1 bottom1B0_2 A0B0_0 A0B0_1 A0B0_2" intLanes=":B0_0_0 :B0_1_0 :B0_1_1 :B0_19_0 :B0_4_0 :B0_5_0 :B0_5_1 :B0_5_2 :B0_20_0 :B0_9_0 :B0_10_0 :B0_10_1 :B0_10_2 :B0_21_0 :B0_14_0 :B0_15_0 :B0_15_1 :B0_15_2 :B0_22_0" shape="390.40,213.60 409.60,213.60 410.04,211.38 410.60,210.60 411.38,210.04 412.38,209.71 413.60,209.60 413.60,190.40 411.38,189.96 410.60,189.40 410.04,188.62 409.71,187.62 409.60,186.40 393.60,186.40 392.80,188.62 391.80,189.40 390.40,189.96 388.60,190.29 386.40,190.40 386.40,209.60 388.62,210.04 389.40,210.60 389.96,211.38 390.29,212.38">
        <request index="0"  response="0000000000000000000" foes="0000000000011100000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111110000111100000" cont="0"/>
        <request index="2"  response="1000000000100000000" foes="1111110000111100000" cont="0"/>
        <request index="3"  response="1000001110100000000" foes="1111001110111100000" cont="1"/>
        <request index="4"  response="0000001110000000000" foes="0000001110000000000" cont="0"/>
        <request index="5"  response="0000011110000001111" foes="1000011110000001111" cont="0"/>
        <request index="6"  response="0000011110000001111" foes="1000011110000001111" cont="0"/>
        <request index="7"  response="0000011110000001111" foes="1000011110000001111" cont="0"/>
        <request index="8"  response="0111011110000001110" foes="0111011110000001110" cont="1"/>
        <request index="9"  response="0000000000000000000" foes="0111000000000000000" cont="0"/>
        <request index="10" response="0000000000100000000" foes="1111000000111111000" cont="0"/>
        <request index="11" response="0000000000100000000" foes="1111000000111111000" cont="0"/>
        <request index="12" response="1000000000100000000" foes="1111000000111111000" cont="0"/>
        <request index="13" response="1000000000100000110" foes="1111000000111100110" cont="1"/>
        <request index="14" response="0000000000000000110" foes="0000000000000000110" cont="0"/>
        <request index="15" response="0000011111000001110" foes="0000011111100001110" cont="0"/>
        <request index="16" response="0000011111000001110" foes="0000011111100001110" cont="0"/>
        <request index="17" response="0000011111000001110" foes="0000011111100001110" cont="0"/>
        <request index="18" response="0000011110011101110" foes="0000011110011101110" cont="1"/>
    </junction>
    <junction id="B1" type="traffic_light" x="400.00" y="400.00" incLanes="B2B1_0 B2B1_1 B2B1_2 C1B1_0 C1B1_1 C1B1_2 B0B1_0 B0B1_1 B0B1_2 A1B1_0 A1B1_1 A1B1_2" intLanes=":B1_0_0 :B1_1_0 :B1_1_1 :B1_1_2 :B1_20_0 :B1_5_0 :B1_6_0 :B1_6_1 :B1_6_2 :B1_21_0 :B1_10_0 :B1_11_0 :B1_11_1 :B1_11_2 :B1_22_0 :B1_15_0 :B1_16_0 :B1_16_1 :B1_16_2 :B1_23_0" shape="390.40,413.60 409.60,413.60 410.04,411.38 410.60,410.60 411.38,410.04 412.38,409.71 413.60,409.60 413.60,390.40 411.38,389.96 410.60,389.40 410.04,388.62 409.71,387.62 409.60,386.40 390.40,386.40 389.96,388.62 389.40,389.40 388.62,389.96 387.62,390.29 386.40,390.40 386.40,409.60 388.62,410.04 389.40,410.60 389.96,411.38 390.29,412.38">
        <request index="0"  response="00000000000000000000" foes="00000000000111000000" cont="0"/>
        <request index="1"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="2"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="3"  response="10000000001000000000" foes="11111100001111000000" cont="0"/>
        <request index="4"  response="10000011101000000000" foes="11110011101111000000" cont="1"/>
        <request index="5"  response="00000011100000000000" foes="00000011100000000000" cont="0"/>
        <request index="6"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="7"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="8"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="9"  response="01110111100000011110" foes="01110111100000011110" cont="1"/>
        <request index="10" response="00000000000000000000" foes="01110000000000000000" cont="0"/>
        <request index="11" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="12" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="13" response="10000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="14" response="10000000001000001110" foes="11110000001111001110" cont="1"/>
        <request index="15" response="00000000000000001110" foes="00000000000000001110" cont="0"/>
        <request index="16" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="17" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="18" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="19" response="00000111100111011110" foes="00000111100111011110" cont="1"/>
    </junction>
    <junction id="B2" type="traffic_light" x="400.00" y="600.00" incLanes="B3B2_0 B3B2_1 B3B2_2 C2B2_0 C2B2_1 C2B2_2 B1B2_0 B1B2_1 B1B2_2 A2B2_0 A2B2_1 A2B2_2" intLanes=":B2_0_0 :B2_1_0 :B2_1_1 :B2_1_2 :B2_20_0 :B2_5_0 :B2_6_0 :B2_6_1 :B2_6_2 :B2_21_0 :B2_10_0 :B2_11_0 :B2_11_1 :B2_11_2 :B2_22_0 :B2_15_0 :B2_16_0 :B2_16_1 :B2_16_2 :B2_23_0" shape="390.40,613.60 409.60,613.60 410.04,611.38 410.60,610.60 411.38,610.04 412.38,609.71 413.60,609.60 413.60,590.40 411.38,589.96 410.60,589.40 410.04,588.62 409.71,587.62 409.60,586.40 390.40,586.40 389.96,588.62 389.40,589.40 388.62,589.96 387.62,590.29 386.40,590.40 386.40,609.60 388.62,610.04 389.40,610.60 389.96,611.38 390.29,612.38">
        <request index="0"  response="00000000000000000000" foes="00000000000111000000" cont="0"/>
        <request index="1"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="2"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="3"  response="10000000001000000000" foes="11111100001111000000" cont="0"/>
        <request index="4"  response="10000011101000000000" foes="11110011101111000000" cont="1"/>
        <request index="5"  response="00000011100000000000" foes="00000011100000000000" cont="0"/>
        <request index="6"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="7"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="8"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="9"  response="01110111100000011110" foes="01110111100000011110" cont="1"/>
        <request index="10" response="00000000000000000000" foes="01110000000000000000" cont="0"/>
        <request index="11" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="12" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="13" response="10000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="14" response="10000000001000001110" foes="11110000001111001110" cont="1"/>
        <request index="15" response="00000000000000001110" foes="00000000000000001110" cont="0"/>
        <request index="16" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="17" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="18" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="19" response="00000111100111011110" foes="00000111100111011110" cont="1"/>
    </junction>
    <junction id="B3" type="traffic_light" x="400.00" y="800.00" incLanes="top1B3_0 top1B3_1 top1B3_2 C3B3_0 C3B3_1 C3B3_2 B2B3_0 B2B3_1 B2B3_2 A3B3_0 A3B3_1 A3B3_2" intLanes=":B3_0_0 :B3_1_0 :B3_1_1 :B3_1_2 :B3_19_0 :B3_5_0 :B3_6_0 :B3_6_1 :B3_6_2 :B3_20_0 :B3_10_0 :B3_11_0 :B3_11_1 :B3_21_0 :B3_14_0 :B3_15_0 :B3_15_1 :B3_15_2 :B3_22_0" shape="390.40,813.60 406.40,813.60 407.20,811.38 408.20,810.60 409.60,810.04 411.40,809.71 413.60,809.60 413.60,790.40 411.38,789.96 410.60,789.40 410.04,788.62 409.71,787.62 409.60,786.40 390.40,786.40 389.96,788.62 389.40,789.40 388.62,789.96 387.62,790.29 386.40,790.40 386.40,809.60 388.62,810.04 389.40,810.60 389.96,811.38 390.29,812.38">
        <request index="0"  response="0000000000000000000" foes="0000000000111000000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111110001111000000" cont="0"/>
        <request index="2"  response="1000000000000000000" foes="1111110001111000000" cont="0"/>
        <request index="3"  response="1000000001000000000" foes="1111110001111000000" cont="0"/>
        <request index="4"  response="1000001101000000000" foes="1111001101111000000" cont="1"/>
        <request index="5"  response="0000001100000000000" foes="0000001100000000000" cont="0"/>
        <request index="6"  response="0000011100000011111" foes="1000011100000011111" cont="0"/>
        <request index="7"  response="0000011100000011111" foes="1000011100000011111" cont="0"/>
        <request index="8"  response="0000011100000011111" foes="1000011100000011111" cont="0"/>
        <request index="9"  response="0111011100000011110" foes="0111011100000011110" cont="1"/>
        <request index="10" response="0000000000000000000" foes="0111000000000000000" cont="0"/>
        <request index="11" response="0000000001000000000" foes="1111000001111110000" cont="0"/>
        <request index="12" response="1000000001000000000" foes="1111000001111110000" cont="0"/>
        <request index="13" response="1000000001000001110" foes="1111000001111001110" cont="1"/>
        <request index="14" response="0000000000000001110" foes="0000000000000001110" cont="0"/>
        <request index="15" response="0000011110000011110" foes="0000011111000011110" cont="0"/>
        <request index="16" response="0000011110000011110" foes="0000011111000011110" cont="0"/>
        <request index="17" response="0000011110000011110" foes="0000011111000011110" cont="0"/>
        <request index="18" response="0000011100111011110" foes="0000011100111011110" cont="1"/>
    </junction>
    <junction id="C0" type="traffic_light" x="600.00" y="200.00" incLanes="C1C0_0 C1C0_1 C1C0_2 D0C0_0 D0C0_1 D0C0_2 bottom2C0_0 bottom2C0_1 bottom2C0_2 B0C0_0 B0C0_1 B0C0_2" intLanes=":C0_0_0 :C0_1_0 :C0_1_1 :C0_19_0 :C0_4_0 :C0_5_0 :C0_5_1 :C0_5_2 :C0_20_0 :C0_9_0 :C0_10_0 :C0_10_1 :C0_10_2 :C0_21_0 :C0_14_0 :C0_15_0 :C0_15_1 :C0_15_2 :C0_22_0" shape="590.40,213.60 609.60,213.60 610.04,211.38 610.60,210.60 611.38,210.04 612.38,209.71 613.60,209.60 613.60,190.40 611.38,189.96 610.60,189.40 610.04,188.62 609.71,187.62 609.60,186.40 593.60,186.40 592.80,188.62 591.80,189.40 590.40,189.96 588.60,190.29 586.40,190.40 586.40,209.60 588.62,210.04 589.40,210.60 589.96,211.38 590.29,212.38">
        <request index="0"  response="0000000000000000000" foes="0000000000011100000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111110000111100000" cont="0"/>
        <request index="2"  response="1000000000100000000" foes="1111110000111100000" cont="0"/>
        <request index="3"  response="1000001110100000000" foes="1111001110111100000" cont="1"/>
        <request index="4"  response="0000001110000000000" foes="0000001110000000000" cont="0"/>
        <request index="5"  response="0000011110000001111" foes="1000011110000001111" cont="0"/>
        <request index="6"  response="0000011110000001111" foes="1000011110000001111" cont="0"/>
        <request index="7"  response="0000011110000001111" foes="1000011110000001111" cont="0"/>
        <request index="8"  response="0111011110000001110" foes="0111011110000001110" cont="1"/>
        <request index="9"  response="0000000000000000000" foes="0111000000000000000" cont="0"/>
        <request index="10" response="0000000000100000000" foes="1111000000111111000" cont="0"/>
        <request index="11" response="0000000000100000000" foes="1111000000111111000" cont="0"/>
        <request index="12" response="1000000000100000000" foes="1111000000111111000" cont="0"/>
        <request index="13" response="1000000000100000110" foes="1111000000111100110" cont="1"/>
        <request index="14" response="0000000000000000110" foes="0000000000000000110" cont="0"/>
        <request index="15" response="0000011111000001110" foes="0000011111100001110" cont="0"/>
        <request index="16" response="0000011111000001110" foes="0000011111100001110" cont="0"/>
        <request index="17" response="0000011111000001110" foes="0000011111100001110" cont="0"/>
        <request index="18" response="0000011110011101110" foes="0000011110011101110" cont="1"/>
    </junction>
    <junction id="C1" type="traffic_light" x="600.00" y="400.00" incLanes="C2C1_0 C2C1_1 C2C1_2 D1C1_0 D1C1_1 D1C1_2 C0C1_0 C0C1_1 C0C1_2 B1C1_0 B1C1_1 B1C1_2" intLanes=":C1_0_0 :C1_1_0 :C1_1_1 :C1_1_2 :C1_20_0 :C1_5_0 :C1_6_0 :C1_6_1 :C1_6_2 :C1_21_0 :C1_10_0 :C1_11_0 :C1_11_1 :C1_11_2 :C1_22_0 :C1_15_0 :C1_16_0 :C1_16_1 :C1_16_2 :C1_23_0" shape="590.40,413.60 609.60,413.60 610.04,411.38 610.60,410.60 611.38,410.04 612.38,409.71 613.60,409.60 613.60,390.40 611.38,389.96 610.60,389.40 610.04,388.62 609.71,387.62 609.60,386.40 590.40,386.40 589.96,388.62 589.40,389.40 588.62,389.96 587.62,390.29 586.40,390.40 586.40,409.60 588.62,410.04 589.40,410.60 589.96,411.38 590.29,412.38">
        <request index="0"  response="00000000000000000000" foes="00000000000111000000" cont="0"/>
        <request index="1"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="2"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="3"  response="10000000001000000000" foes="11111100001111000000" cont="0"/>
        <request index="4"  response="10000011101000000000" foes="11110011101111000000" cont="1"/>
        <request index="5"  response="00000011100000000000" foes="00000011100000000000" cont="0"/>
        <request index="6"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="7"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="8"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="9"  response="01110111100000011110" foes="01110111100000011110" cont="1"/>
        <request index="10" response="00000000000000000000" foes="01110000000000000000" cont="0"/>
        <request index="11" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="12" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="13" response="10000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="14" response="10000000001000001110" foes="11110000001111001110" cont="1"/>
        <request index="15" response="00000000000000001110" foes="00000000000000001110" cont="0"/>
        <request index="16" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="17" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="18" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="19" response="00000111100111011110" foes="00000111100111011110" cont="1"/>
    </junction>
    <junction id="C2" type="traffic_light" x="600.00" y="600.00" incLanes="C3C2_0 C3C2_1 C3C2_2 D2C2_0 D2C2_1 D2C2_2 C1C2_0 C1C2_1 C1C2_2 B2C2_0 B2C2_1 B2C2_2" intLanes=":C2_0_0 :C2_1_0 :C2_1_1 :C2_1_2 :C2_20_0 :C2_5_0 :C2_6_0 :C2_6_1 :C2_6_2 :C2_21_0 :C2_10_0 :C2_11_0 :C2_11_1 :C2_11_2 :C2_22_0 :C2_15_0 :C2_16_0 :C2_16_1 :C2_16_2 :C2_23_0" shape="590.40,613.60 609.60,613.60 610.04,611.38 610.60,610.60 611.38,610.04 612.38,609.71 613.60,609.60 613.60,590.40 611.38,589.96 610.60,589.40 610.04,588.62 609.71,587.62 609.60,586.40 590.40,586.40 589.96,588.62 589.40,589.40 588.62,589.96 587.62,590.29 586.40,590.40 586.40,609.60 588.62,610.04 589.40,610.60 589.96,611.38 590.29,612.38">
        <request index="0"  response="00000000000000000000" foes="00000000000111000000" cont="0"/>
        <request index="1"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="2"  response="10000000000000000000" foes="11111100001111000000" cont="0"/>
        <request index="3"  response="10000000001000000000" foes="11111100001111000000" cont="0"/>
        <request index="4"  response="10000011101000000000" foes="11110011101111000000" cont="1"/>
        <request index="5"  response="00000011100000000000" foes="00000011100000000000" cont="0"/>
        <request index="6"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="7"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="8"  response="00000111100000011111" foes="10000111100000011111" cont="0"/>
        <request index="9"  response="01110111100000011110" foes="01110111100000011110" cont="1"/>
        <request index="10" response="00000000000000000000" foes="01110000000000000000" cont="0"/>
        <request index="11" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="12" response="00000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="13" response="10000000001000000000" foes="11110000001111110000" cont="0"/>
        <request index="14" response="10000000001000001110" foes="11110000001111001110" cont="1"/>
        <request index="15" response="00000000000000001110" foes="00000000000000001110" cont="0"/>
        <request index="16" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="17" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="18" response="00000111110000011110" foes="00000111111000011110" cont="0"/>
        <request index="19" response="00000111100111011110" foes="00000111100111011110" cont="1"/>
    </junction>
    <junction id="C3" type="traffic_light" x="600.00" y="800.00" incLanes="top2C3_0 top2C3_1 top2C3_2 D3C3_0 D3C3_1 D3C3_2 C2C3_0 C2C3_1 C2C3_2 B3C3_0 B3C3_1 B3C3_2" intLanes=":C3_0_0 :C3_1_0 :C3_1_1 :C3_1_2 :C3_19_0 :C3_5_0 :C3_6_0 :C3_6_1 :C3_6_2 :C3_20_0 :C3_10_0 :C3_11_0 :C3_11_1 :C3_21_0 :C3_14_0 :C3_15_0 :C3_15_1 :C3_15_2 :C3_22_0" shape="590.40,813.60 606.40,813.60 607.20,811.38 608.20,810.60 609.60,810.04 611.40,809.71 613.60,809.60 613.60,790.40 611.38,789.96 610.60,789.40 610.04,788.62 609.71,787.62 609.60,786.40 590.40,786.40 589.96,788.62 589.40,789.40 588.62,789.96 587.62,790.29 586.40,790.40 586.40,809.60 588.62,810.04 589.40,810.60 589.96,811.38 590.29,812.38">
        <request index="0"  response="0000000000000000000" foes="0000000000111000000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111110001111000000" cont="0"/>
        <request index="2"  response="1000000000000000000" foes="1111110001111000000" cont="0"/>
        <request index="3"  response="1000000001000000000" foes="1111110001111000000" cont="0"/>
        <request index="4"  response="1000001101000000000" foes="1111001101111000000" cont="1"/>
        <request index="5"  response="0000001100000000000" foes="0000001100000000000" cont="0"/>
        <request index="6"  response="0000011100000011111" foes="1000011100000011111" cont="0"/>
        <request index="7"  response="0000011100000011111" foes="1000011100000011111" cont="0"/>
        <request index="8"  response="0000011100000011111" foes="1000011100000011111" cont="0"/>
        <request index="9"  response="0111011100000011110" foes="0111011100000011110" cont="1"/>
        <request index="10" response="0000000000000000000" foes="0111000000000000000" cont="0"/>
        <request index="11" response="0000000001000000000" foes="1111000001111110000" cont="0"/>
        <request index="12" response="1000000001000000000" foes="1111000001111110000" cont="0"/>
        <request index="13" response="1000000001000001110" foes="1111000001111001110" cont="1"/>
        <request index="14" response="0000000000000001110" foes="0000000000000001110" cont="0"/>
        <request index="15" response="0000011110000011110" foes="0000011111000011110" cont="0"/>
        <request index="16" response="0000011110000011110" foes="0000011111000011110" cont="0"/>
        <request index="17" response="0000011110000011110" foes="0000011111000011110" cont="0"/>
        <request index="18" response="0000011100111011110" foes="0000011100111011110" cont="1"/>
    </junction>
    <junction id="D0" type="traffic_light" x="800.00" y="200.00" incLanes="D1D0_0 D1D0_1 D1D0_2 right0D0_0 right0D0_1 right0D0_2 bottom3D0_0 bottom3D0_1 bottom3D0_2 C0D0_0 C0D0_1 C0D0_2" intLanes=":D0_0_0 :D0_1_0 :D0_1_1 :D0_18_0 :D0_4_0 :D0_5_0 :D0_5_1 :D0_5_2 :D0_19_0 :D0_9_0 :D0_10_0 :D0_10_1 :D0_10_2 :D0_20_0 :D0_14_0 :D0_15_0 :D0_15_1 :D0_21_0" shape="790.40,213.60 809.60,213.60 810.04,211.38 810.60,210.60 811.38,210.04 812.38,209.71 813.60,209.60 813.60,193.60 811.38,192.80 810.60,191.80 810.04,190.40 809.71,188.60 809.60,186.40 793.60,186.40 792.80,188.62 791.80,189.40 790.40,189.96 788.60,190.29 786.40,190.40 786.40,209.60 788.62,210.04 789.40,210.60 789.96,211.38 790.29,212.38">
        <request index="0"  response="000000000000000000" foes="000000000011100000" cont="0"/>
        <request index="1"  response="100000000000000000" foes="111110000111100000" cont="0"/>
        <request index="2"  response="100000000100000000" foes="111110000111100000" cont="0"/>
        <request index="3"  response="100001110100000000" foes="111001110111100000" cont="1"/>
        <request index="4"  response="000001110000000000" foes="000001110000000000" cont="0"/>
        <request index="5"  response="000011110000001111" foes="100011110000001111" cont="0"/>
        <request index="6"  response="000011110000001111" foes="100011110000001111" cont="0"/>
        <request index="7"  response="000011110000001111" foes="100011110000001111" cont="0"/>
        <request index="8"  response="011011110000001110" foes="011011110000001110" cont="1"/>
        <request index="9"  response="000000000000000000" foes="011000000000000000" cont="0"/>
        <request index="10" response="000000000100000000" foes="111000000111111000" cont="0"/>
        <request index="11" response="000000000100000000" foes="111000000111111000" cont="0"/>
        <request index="12" response="100000000100000000" foes="111000000111111000" cont="0"/>
        <request index="13" response="100000000100000110" foes="111000000111100110" cont="1"/>
        <request index="14" response="000000000000000110" foes="000000000000000110" cont="0"/>
        <request index="15" response="000011111000001110" foes="000011111100001110" cont="0"/>
        <request index="16" response="000011111000001110" foes="000011111100001110" cont="0"/>
        <request index="17" response="000011110011101110" foes="000011110011101110" cont="1"/>
    </junction>
    <junction id="D1" type="traffic_light" x="800.00" y="400.00" incLanes="D2D1_0 D2D1_1 D2D1_2 right1D1_0 right1D1_1 right1D1_2 D0D1_0 D0D1_1 D0D1_2 C1D1_0 C1D1_1 C1D1_2" intLanes=":D1_0_0 :D1_1_0 :D1_1_1 :D1_1_2 :D1_19_0 :D1_5_0 :D1_6_0 :D1_6_1 :D1_6_2 :D1_20_0 :D1_10_0 :D1_11_0 :D1_11_1 :D1_11_2 :D1_21_0 :D1_15_0 :D1_16_0 :D1_16_1 :D1_22_0" shape="790.40,413.60 809.60,413.60 810.04,411.38 810.60,410.60 811.38,410.04 812.38,409.71 813.60,409.60 813.60,393.60 811.38,392.80 810.60,391.80 810.04,390.40 809.71,388.60 809.60,386.40 790.40,386.40 789.96,388.62 789.40,389.40 788.62,389.96 787.62,390.29 786.40,390.40 786.40,409.60 788.62,410.04 789.40,410.60 789.96,411.38 790.29,412.38">
        <request index="0"  response="0000000000000000000" foes="0000000000111000000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111100001111000000" cont="0"/>
        <request index="2"  response="1000000000000000000" foes="1111100001111000000" cont="0"/>
        <request index="3"  response="1000000001000000000" foes="1111100001111000000" cont="0"/>
        <request index="4"  response="1000011101000000000" foes="1110011101111000000" cont="1"/>
        <request index="5"  response="0000011100000000000" foes="0000011100000000000" cont="0"/>
        <request index="6"  response="0000111100000011111" foes="1000111100000011111" cont="0"/>
        <request index="7"  response="0000111100000011111" foes="1000111100000011111" cont="0"/>
        <request index="8"  response="0000111100000011111" foes="1000111100000011111" cont="0"/>
        <request index="9"  response="0110111100000011110" foes="0110111100000011110" cont="1"/>
        <request index="10" response="0000000000000000000" foes="0110000000000000000" cont="0"/>
        <request index="11" response="0000000001000000000" foes="1110000001111110000" cont="0"/>
        <request index="12" response="0000000001000000000" foes="1110000001111110000" cont="0"/>
        <request index="13" response="1000000001000000000" foes="1110000001111110000" cont="0"/>
        <request index="14" response="1000000001000001110" foes="1110000001111001110" cont="1"/>
        <request index="15" response="0000000000000001110" foes="0000000000000001110" cont="0"/>
        <request index="16" response="0000111110000011110" foes="0000111111000011110" cont="0"/>
        <request index="17" response="0000111110000011110" foes="0000111111000011110" cont="0"/>
        <request index="18" response="0000111100111011110" foes="0000111100111011110" cont="1"/>
    </junction>
    <junction id="D2" type="traffic_light" x="800.00" y="600.00" incLanes="D3D2_0 D3D2_1 D3D2_2 right2D2_0 right2D2_1 right2D2_2 D1D2_0 D1D2_1 D1D2_2 C2D2_0 C2D2_1 C2D2_2" intLanes=":D2_0_0 :D2_1_0 :D2_1_1 :D2_1_2 :D2_19_0 :D2_5_0 :D2_6_0 :D2_6_1 :D2_6_2 :D2_20_0 :D2_10_0 :D2_11_0 :D2_11_1 :D2_11_2 :D2_21_0 :D2_15_0 :D2_16_0 :D2_16_1 :D2_22_0" shape="790.40,613.60 809.60,613.60 810.04,611.38 810.60,610.60 811.38,610.04 812.38,609.71 813.60,609.60 813.60,593.60 811.38,592.80 810.60,591.80 810.04,590.40 809.71,588.60 809.60,586.40 790.40,586.40 789.96,588.62 789.40,589.40 788.62,589.96 787.62,590.29 786.40,590.40 786.40,609.60 788.62,610.04 789.40,610.60 789.96,611.38 790.29,612.38">
        <request index="0"  response="0000000000000000000" foes="0000000000111000000" cont="0"/>
        <request index="1"  response="1000000000000000000" foes="1111100001111000000" cont="0"/>
        <request index="2"  response="1000000000000000000" foes="1111100001111000000" cont="0"/>
        <request index="3"  response="1000000001000000000" foes="1111100001111000000" cont="0"/>
        <request index="4"  response="1000011101000000000" foes="1110011101111000000" cont="1"/>
        <request index="5"  response="0000011100000000000" foes="0000011100000000000" cont="0"/>
        <request index="6"  response="0000111100000011111" foes="1000111100000011111" cont="0"/>
        <request index="7"  response="0000111100000011111" foes="1000111100000011111" cont="0"/>
        <request index="8"  response="0000111100000011111" foes="1000111100000011111" cont="0"/>
        <request index="9"  response="0110111100000011110" foes="0110111100000011110" cont="1"/>
        <request index="10" response="0000000000000000000" foes="0110000000000000000" cont="0"/>
        <request index="11" response="0000000001000000000" foes="1110000001111110000" cont="0"/>
        <request index="12" response="0000000001000000000" foes="1110000001111110000" cont="0"/>
        <request index="13" response="1000000001000000000" foes="1110000001111110000" cont="0"/>
        <request index="14" response="1000000001000001110" foes="1110000001111001110" cont="1"/>
        <request index="15" response="0000000000000001110" foes="0000000000000001110" cont="0"/>
        <request index="16" response="0000111110000011110" foes="0000111111000011110" cont="0"/>
        <request index="17" response="0000111110000011110" foes="0000111111000011110" cont="0"/>
        <request index="18" response="0000111100111011110" foes="0000111100111011110" cont="1"/>
    </junction>
    <junction id="D3" type="traffic_light" x="800.00" y="800.00" incLanes="top3D3_0 top3D3_1 top3D3_2 right3D3_0 right3D3_1 right3D3_2 D2D3_0 D2D3_1 D2D3_2 C3D3_0 C3D3_1 C3D3_2" intLanes=":D3_0_0 :D3_1_0 :D3_1_1 :D3_1_2 :D3_18_0 :D3_5_0 :D3_6_0 :D3_6_1 :D3_6_2 :D3_19_0 :D3_10_0 :D3_11_0 :D3_11_1 :D3_20_0 :D3_14_0 :D3_15_0 :D3_15_1 :D3_21_0" shape="790.40,813.60 806.40,813.60 807.20,811.38 808.20,810.60 809.60,810.04 811.40,809.71 813.60,809.60 813.60,793.60 811.38,792.80 810.60,791.80 810.04,790.40 809.71,788.60 809.60,786.40 790.40,786.40 789.96,788.62 789.40,789.40 788.62,789.96 787.62,790.29 786.40,790.40 786.40,809.60 788.62,810.04 789.40,810.60 789.96,811.38 790.29,812.38">
        <request index="0"  response="000000000000000000" foes="000000000111000000" cont="0"/>
        <request index="1"  response="100000000000000000" foes="111110001111000000" cont="0"/>
        <request index="2"  response="100000000000000000" foes="111110001111000000" cont="0"/>
        <request index="3"  response="100000001000000000" foes="111110001111000000" cont="0"/>
        <request index="4"  response="100001101000000000" foes="111001101111000000" cont="1"/>
        <request index="5"  response="000001100000000000" foes="000001100000000000" cont="0"/>
        <request index="6"  response="000011100000011111" foes="100011100000011111" cont="0"/>
        <request index="7"  response="000011100000011111" foes="100011100000011111" cont="0"/>
        <request index="8"  response="000011100000011111" foes="100011100000011111" cont="0"/>
        <request index="9"  response="011011100000011110" foes="011011100000011110" cont="1"/>
        <request index="10" response="000000000000000000" foes="011000000000000000" cont="0"/>
        <request index="11" response="000000001000000000" foes="111000001111110000" cont="0"/>
        <request index="12" response="100000001000000000" foes="111000001111110000" cont="0"/>
        <request index="13" response="100000001000001110" foes="111000001111001110" cont="1"/>
        <request index="14" response="000000000000001110" foes="000000000000001110" cont="0"/>
        <request index="15" response="000011110000011110" foes="000011111000011110" cont="0"/>
        <request index="16" response="000011110000011110" foes="000011111000011110" cont="0"/>
        <request index="17" response="000011100111011110" foes="000011100111011110" cont="1"/>
    </junction>
    <junction id="bottom0" type="dead_end" x="200.00" y="0.00" incLanes="A0bottom0_0 A0bottom0_1" intLanes="" shape="200.00,0.00 193.60,0.00 200.00,0.00" fringe="outer"/>
    <junction id="bottom1" type="dead_end" x="400.00" y="0.00" incLanes="B0bottom1_0 B0bottom1_1" intLanes="" shape="400.00,0.00 393.60,0.00 400.00,0.00" fringe="outer"/>
    <junction id="bottom2" type="dead_end" x="600.00" y="0.00" incLanes="C0bottom2_0 C0bottom2_1" intLanes="" shape="600.00,0.00 593.60,0.00 600.00,0.00" fringe="outer"/>
    <junction id="bottom3" type="dead_end" x="800.00" y="0.00" incLanes="D0bottom3_0 D0bottom3_1" intLanes="" shape="800.00,0.00 793.60,0.00 800.00,0.00" fringe="outer"/>
    <junction id="left0" type="dead_end" x="0.00" y="200.00" incLanes="A0left0_0 A0left0_1" intLanes="" shape="0.00,200.00 0.00,206.40 0.00,200.00" fringe="outer"/>
    <junction id="left1" type="dead_end" x="0.00" y="400.00" incLanes="A1left1_0 A1left1_1" intLanes="" shape="0.00,400.00 0.00,406.40 0.00,400.00" fringe="outer"/>
    <junction id="left2" type="dead_end" x="0.00" y="600.00" incLanes="A2left2_0 A2left2_1" intLanes="" shape="0.00,600.00 0.00,606.40 0.00,600.00" fringe="outer"/>
    <junction id="left3" type="dead_end" x="0.00" y="800.00" incLanes="A3left3_0 A3left3_1" intLanes="" shape="0.00,800.00 0.00,806.40 0.00,800.00" fringe="outer"/>
    <junction id="right0" type="dead_end" x="1000.00" y="200.00" incLanes="D0right0_0 D0right0_1" intLanes="" shape="1000.00,200.00 1000.00,193.60 1000.00,200.00" fringe="outer"/>
    <junction id="right1" type="dead_end" x="1000.00" y="400.00" incLanes="D1right1_0 D1right1_1" intLanes="" shape="1000.00,400.00 1000.00,393.60 1000.00,400.00" fringe="outer"/>
    <junction id="right2" type="dead_end" x="1000.00" y="600.00" incLanes="D2right2_0 D2right2_1" intLanes="" shape="1000.00,600.00 1000.00,593.60 1000.00,600.00" fringe="outer"/>
    <junction id="right3" type="dead_end" x="1000.00" y="800.00" incLanes="D3right3_0 D3right3_1" intLanes="" shape="1000.00,800.00 1000.00,793.60 1000.00,800.00" fringe="outer"/>
    <junction id="top0" type="dead_end" x="200.00" y="1000.00" incLanes="A3top0_0 A3top0_1" intLanes="" shape="200.00,1000.00 206.40,1000.00 200.00,1000.00" fringe="outer"/>
    <junction id="top1" type="dead_end" x="400.00" y="1000.00" incLanes="B3top1_0 B3top1_1" intLanes="" shape="400.00,1000.00 406.40,1000.00 400.00,1000.00" fringe="outer"/>
    <junction id="top2" type="dead_end" x="600.00" y="1000.00" incLanes="C3top2_0 C3top2_1" intLanes="" shape="600.00,1000.00 606.40,1000.00 600.00,1000.00" fringe="outer"/>
    <junction id="top3" type="dead_end" x="800.00" y="1000.00" incLanes="D3top3_0 D3top3_1" intLanes="" shape="800.00,1000.00 806.40,1000.00 800.00,1000.00" fringe="outer"/>

    <junction id=":A0_18_0" type="internal" x="199.11" y="208.64" incLanes=":A0_3_0 bottom0A0_0 bottom0A0_1 bottom0A0_2" intLanes=":A0_5_0 :A0_5_1 :A0_7_0 :A0_8_0 :A0_9_0 :A0_9_1 :A0_9_2 :A0_14_0 :A0_14_1 :A0_14_2 :A0_17_0"/>
    <junction id=":A0_19_0" type="internal" x="208.64" y="200.89" incLanes=":A0_7_0 left0A0_0 left0A0_1 left0A0_2" intLanes=":A0_1_0 :A0_1_1 :A0_3_0 :A0_9_0 :A0_9_1 :A0_9_2 :A0_12_0 :A0_13_0 :A0_14_0 :A0_14_1 :A0_14_2"/>
    <junction id=":A0_20_0" type="internal" x="200.42" y="193.43" incLanes=":A0_12_0 A1A0_0 A1A0_1" intLanes=":A0_0_0 :A0_1_0 :A0_1_1 :A0_5_0 :A0_5_1 :A0_7_0 :A0_14_0 :A0_14_1 :A0_14_2 :A0_17_0"/>
    <junction id=":A0_21_0" type="internal" x="193.43" y="199.58" incLanes=":A0_17_0 B0A0_0 B0A0_1" intLanes=":A0_1_0 :A0_1_1 :A0_3_0 :A0_4_0 :A0_5_0 :A0_5_1 :A0_9_0 :A0_9_1 :A0_9_2 :A0_12_0"/>
    <junction id=":A1_19_0" type="internal" x="199.11" y="408.64" incLanes=":A1_4_0 A0A1_0 A0A1_1 A0A1_2" intLanes=":A1_6_0 :A1_6_1 :A1_8_0 :A1_9_0 :A1_10_0 :A1_10_1 :A1_10_2 :A1_15_0 :A1_15_1 :A1_15_2 :A1_18_0"/>
    <junction id=":A1_20_0" type="internal" x="208.64" y="400.89" incLanes=":A1_8_0 left1A1_0 left1A1_1 left1A1_2" intLanes=":A1_1_0 :A1_1_1 :A1_1_2 :A1_4_0 :A1_10_0 :A1_10_1 :A1_10_2 :A1_13_0 :A1_14_0 :A1_15_0 :A1_15_1 :A1_15_2"/>
    <junction id=":A1_21_0" type="internal" x="200.89" y="391.36" incLanes=":A1_13_0 A2A1_0 A2A1_1 A2A1_2" intLanes=":A1_0_0 :A1_1_0 :A1_1_1 :A1_1_2 :A1_6_0 :A1_6_1 :A1_8_0 :A1_15_0 :A1_15_1 :A1_15_2 :A1_18_0"/>
    <junction id=":A1_22_0" type="internal" x="193.43" y="399.58" incLanes=":A1_18_0 B1A1_0 B1A1_1" intLanes=":A1_1_0 :A1_1_1 :A1_1_2 :A1_4_0 :A1_5_0 :A1_6_0 :A1_6_1 :A1_10_0 :A1_10_1 :A1_10_2 :A1_13_0"/>
    <junction id=":A2_19_0" type="internal" x="199.11" y="608.64" incLanes=":A2_4_0 A1A2_0 A1A2_1 A1A2_2" intLanes=":A2_6_0 :A2_6_1 :A2_8_0 :A2_9_0 :A2_10_0 :A2_10_1 :A2_10_2 :A2_15_0 :A2_15_1 :A2_15_2 :A2_18_0"/>
    <junction id=":A2_20_0" type="internal" x="208.64" y="600.89" incLanes=":A2_8_0 left2A2_0 left2A2_1 left2A2_2" intLanes=":A2_1_0 :A2_1_1 :A2_1_2 :A2_4_0 :A2_10_0 :A2_10_1 :A2_10_2 :A2_13_0 :A2_14_0 :A2_15_0 :A2_15_1 :A2_15_2"/>
    <junction id=":A2_21_0" type="internal" x="200.89" y="591.36" incLanes=":A2_13_0 A3A2_0 A3A2_1 A3A2_2" intLanes=":A2_0_0 :A2_1_0 :A2_1_1 :A2_1_2 :A2_6_0 :A2_6_1 :A2_8_0 :A2_15_0 :A2_15_1 :A2_15_2 :A2_18_0"/>
    <junction id=":A2_22_0" type="internal" x="193.43" y="599.58" incLanes=":A2_18_0 B2A2_0 B2A2_1" intLanes=":A2_1_0 :A2_1_1 :A2_1_2 :A2_4_0 :A2_5_0 :A2_6_0 :A2_6_1 :A2_10_0 :A2_10_1 :A2_10_2 :A2_13_0"/>
    <junction id=":A3_18_0" type="internal" x="199.58" y="806.57" incLanes=":A3_4_0 A2A3_0 A2A3_1" intLanes=":A3_6_0 :A3_6_1 :A3_8_0 :A3_9_0 :A3_10_0 :A3_10_1 :A3_14_0 :A3_14_1 :A3_14_2 :A3_17_0"/>
    <junction id=":A3_19_0" type="internal" x="208.64" y="800.89" incLanes=":A3_8_0 left3A3_0 left3A3_1 left3A3_2" intLanes=":A3_1_0 :A3_1_1 :A3_1_2 :A3_4_0 :A3_10_0 :A3_10_1 :A3_12_0 :A3_13_0 :A3_14_0 :A3_14_1 :A3_14_2"/>
    <junction id=":A3_20_0" type="internal" x="200.89" y="791.36" incLanes=":A3_12_0 top0A3_0 top0A3_1 top0A3_2" intLanes=":A3_0_0 :A3_1_0 :A3_1_1 :A3_1_2 :A3_6_0 :A3_6_1 :A3_8_0 :A3_14_0 :A3_14_1 :A3_14_2 :A3_17_0"/>
    <junction id=":A3_21_0" type="internal" x="193.43" y="799.58" incLanes=":A3_17_0 B3A3_0 B3A3_1" intLanes=":A3_1_0 :A3_1_1 :A3_1_2 :A3_4_0 :A3_5_0 :A3_6_0 :A3_6_1 :A3_10_0 :A3_10_1 :A3_12_0"/>
    <junction id=":B0_19_0" type="internal" x="399.11" y="208.64" incLanes=":B0_3_0 bottom1B0_0 bottom1B0_1 bottom1B0_2" intLanes=":B0_5_0 :B0_5_1 :B0_5_2 :B0_8_0 :B0_9_0 :B0_10_0 :B0_10_1 :B0_10_2 :B0_15_0 :B0_15_1 :B0_15_2 :B0_18_0"/>
    <junction id=":B0_20_0" type="internal" x="408.64" y="200.89" incLanes=":B0_8_0 A0B0_0 A0B0_1 A0B0_2" intLanes=":B0_1_0 :B0_1_1 :B0_3_0 :B0_10_0 :B0_10_1 :B0_10_2 :B0_13_0 :B0_14_0 :B0_15_0 :B0_15_1 :B0_15_2"/>
    <junction id=":B0_21_0" type="internal" x="400.42" y="193.43" incLanes=":B0_13_0 B1B0_0 B1B0_1" intLanes=":B0_0_0 :B0_1_0 :B0_1_1 :B0_5_0 :B0_5_1 :B0_5_2 :B0_8_0 :B0_15_0 :B0_15_1 :B0_15_2 :B0_18_0"/>
    <junction id=":B0_22_0" type="internal" x="391.36" y="199.11" incLanes=":B0_18_0 C0B0_0 C0B0_1 C0B0_2" intLanes=":B0_1_0 :B0_1_1 :B0_3_0 :B0_4_0 :B0_5_0 :B0_5_1 :B0_5_2 :B0_10_0 :B0_10_1 :B0_10_2 :B0_13_0"/>
    <junction id=":B1_20_0" type="internal" x="399.11" y="408.64" incLanes=":B1_4_0 B0B1_0 B0B1_1 B0B1_2" intLanes=":B1_6_0 :B1_6_1 :B1_6_2 :B1_9_0 :B1_10_0 :B1_11_0 :B1_11_1 :B1_11_2 :B1_16_0 :B1_16_1 :B1_16_2 :B1_19_0"/>
    <junction id=":B1_21_0" type="internal" x="408.64" y="400.89" incLanes=":B1_9_0 A1B1_0 A1B1_1 A1B1_2" intLanes=":B1_1_0 :B1_1_1 :B1_1_2 :B1_4_0 :B1_11_0 :B1_11_1 :B1_11_2 :B1_14_0 :B1_15_0 :B1_16_0 :B1_16_1 :B1_16_2"/>
    <junction id=":B1_22_0" type="internal" x="400.89" y="391.36" incLanes=":B1_14_0 B2B1_0 B2B1_1 B2B1_2" intLanes=":B1_0_0 :B1_1_0 :B1_1_1 :B1_1_2 :B1_6_0 :B1_6_1 :B1_6_2 :B1_9_0 :B1_16_0 :B1_16_1 :B1_16_2 :B1_19_0"/>
    <junction id=":B1_23_0" type="internal" x="391.36" y="399.11" incLanes=":B1_19_0 C1B1_0 C1B1_1 C1B1_2" intLanes=":B1_1_0 :B1_1_1 :B1_1_2 :B1_4_0 :B1_5_0 :B1_6_0 :B1_6_1 :B1_6_2 :B1_11_0 :B1_11_1 :B1_11_2 :B1_14_0"/>
    <junction id=":B2_20_0" type="internal" x="399.11" y="608.64" incLanes=":B2_4_0 B1B2_0 B1B2_1 B1B2_2" intLanes=":B2_6_0 :B2_6_1 :B2_6_2 :B2_9_0 :B2_10_0 :B2_11_0 :B2_11_1 :B2_11_2 :B2_16_0 :B2_16_1 :B2_16_2 :B2_19_0"/>
    <junction id=":B2_21_0" type="internal" x="408.64" y="600.89" incLanes=":B2_9_0 A2B2_0 A2B2_1 A2B2_2" intLanes=":B2_1_0 :B2_1_1 :B2_1_2 :B2_4_0 :B2_11_0 :B2_11_1 :B2_11_2 :B2_14_0 :B2_15_0 :B2_16_0 :B2_16_1 :B2_16_2"/>
    <junction id=":B2_22_0" type="internal" x="400.89" y="591.36" incLanes=":B2_14_0 B3B2_0 B3B2_1 B3B2_2" intLanes=":B2_0_0 :B2_1_0 :B2_1_1 :B2_1_2 :B2_6_0 :B2_6_1 :B2_6_2 :B2_9_0 :B2_16_0 :B2_16_1 :B2_16_2 :B2_19_0"/>
    <junction id=":B2_23_0" type="internal" x="391.36" y="599.11" incLanes=":B2_19_0 C2B2_0 C2B2_1 C2B2_2" intLanes=":B2_1_0 :B2_1_1 :B2_1_2 :B2_4_0 :B2_5_0 :B2_6_0 :B2_6_1 :B2_6_2 :B2_11_0 :B2_11_1 :B2_11_2 :B2_14_0"/>
    <junction id=":B3_19_0" type="internal" x="399.58" y="806.57" incLanes=":B3_4_0 B2B3_0 B2B3_1" intLanes=":B3_6_0 :B3_6_1 :B3_6_2 :B3_9_0 :B3_10_0 :B3_11_0 :B3_11_1 :B3_15_0 :B3_15_1 :B3_15_2 :B3_18_0"/>
    <junction id=":B3_20_0" type="internal" x="408.64" y="800.89" incLanes=":B3_9_0 A3B3_0 A3B3_1 A3B3_2" intLanes=":B3_1_0 :B3_1_1 :B3_1_2 :B3_4_0 :B3_11_0 :B3_11_1 :B3_13_0 :B3_14_0 :B3_15_0 :B3_15_1 :B3_15_2"/>
    <junction id=":B3_21_0" type="internal" x="400.89" y="791.36" incLanes=":B3_13_0 top1B3_0 top1B3_1 top1B3_2" intLanes=":B3_0_0 :B3_1_0 :B3_1_1 :B3_1_2 :B3_6_0 :B3_6_1 :B3_6_2 :B3_9_0 :B3_15_0 :B3_15_1 :B3_15_2 :B3_18_0"/>
    <junction id=":B3_22_0" type="internal" x="391.36" y="799.11" incLanes=":B3_18_0 C3B3_0 C3B3_1 C3B3_2" intLanes=":B3_1_0 :B3_1_1 :B3_1_2 :B3_4_0 :B3_5_0 :B3_6_0 :B3_6_1 :B3_6_2 :B3_11_0 :B3_11_1 :B3_13_0"/>
    <junction id=":C0_19_0" type="internal" x="599.11" y="208.64" incLanes=":C0_3_0 bottom2C0_0 bottom2C0_1 bottom2C0_2" intLanes=":C0_5_0 :C0_5_1 :C0_5_2 :C0_8_0 :C0_9_0 :C0_10_0 :C0_10_1 :C0_10_2 :C0_15_0 :C0_15_1 :C0_15_2 :C0_18_0"/>
    <junction id=":C0_20_0" type="internal" x="608.64" y="200.89" incLanes=":C0_8_0 B0C0_0 B0C0_1 B0C0_2" intLanes=":C0_1_0 :C0_1_1 :C0_3_0 :C0_10_0 :C0_10_1 :C0_10_2 :C0_13_0 :C0_14_0 :C0_15_0 :C0_15_1 :C0_15_2"/>
    <junction id=":C0_21_0" type="internal" x="600.42" y="193.43" incLanes=":C0_13_0 C1C0_0 C1C0_1" intLanes=":C0_0_0 :C0_1_0 :C0_1_1 :C0_5_0 :C0_5_1 :C0_5_2 :C0_8_0 :C0_15_0 :C0_15_1 :C0_15_2 :C0_18_0"/>
    <junction id=":C0_22_0" type="internal" x="591.36" y="199.11" incLanes=":C0_18_0 D0C0_0 D0C0_1 D0C0_2" intLanes=":C0_1_0 :C0_1_1 :C0_3_0 :C0_4_0 :C0_5_0 :C0_5_1 :C0_5_2 :C0_10_0 :C0_10_1 :C0_10_2 :C0_13_0"/>
    <junction id=":C1_20_0" type="internal" x="599.11" y="408.64" incLanes=":C1_4_0 C0C1_0 C0C1_1 C0C1_2" intLanes=":C1_6_0 :C1_6_1 :C1_6_2 :C1_9_0 :C1_10_0 :C1_11_0 :C1_11_1 :C1_11_2 :C1_16_0 :C1_16_1 :C1_16_2 :C1_19_0"/>
    <junction id=":C1_21_0" type="internal" x="608.64" y="400.89" incLanes=":C1_9_0 B1C1_0 B1C1_1 B1C1_2" intLanes=":C1_1_0 :C1_1_1 :C1_1_2 :C1_4_0 :C1_11_0 :C1_11_1 :C1_11_2 :C1_14_0 :C1_15_0 :C1_16_0 :C1_16_1 :C1_16_2"/>
    <junction id=":C1_22_0" type="internal" x="600.89" y="391.36" incLanes=":C1_14_0 C2C1_0 C2C1_1 C2C1_2" intLanes=":C1_0_0 :C1_1_0 :C1_1_1 :C1_1_2 :C1_6_0 :C1_6_1 :C1_6_2 :C1_9_0 :C1_16_0 :C1_16_1 :C1_16_2 :C1_19_0"/>
    <junction id=":C1_23_0" type="internal" x="591.36" y="399.11" incLanes=":C1_19_0 D1C1_0 D1C1_1 D1C1_2" intLanes=":C1_1_0 :C1_1_1 :C1_1_2 :C1_4_0 :C1_5_0 :C1_6_0 :C1_6_1 :C1_6_2 :C1_11_0 :C1_11_1 :C1_11_2 :C1_14_0"/>
    <junction id=":C2_20_0" type="internal" x="599.11" y="608.64" incLanes=":C2_4_0 C1C2_0 C1C2_1 C1C2_2" intLanes=":C2_6_0 :C2_6_1 :C2_6_2 :C2_9_0 :C2_10_0 :C2_11_0 :C2_11_1 :C2_11_2 :C2_16_0 :C2_16_1 :C2_16_2 :C2_19_0"/>
    <junction id=":C2_21_0" type="internal" x="608.64" y="600.89" incLanes=":C2_9_0 B2C2_0 B2C2_1 B2C2_2" intLanes=":C2_1_0 :C2_1_1 :C2_1_2 :C2_4_0 :C2_11_0 :C2_11_1 :C2_11_2 :C2_14_0 :C2_15_0 :C2_16_0 :C2_16_1 :C2_16_2"/>
    <junction id=":C2_22_0" type="internal" x="600.89" y="591.36" incLanes=":C2_14_0 C3C2_0 C3C2_1 C3C2_2" intLanes=":C2_0_0 :C2_1_0 :C2_1_1 :C2_1_2 :C2_6_0 :C2_6_1 :C2_6_2 :C2_9_0 :C2_16_0 :C2_16_1 :C2_16_2 :C2_19_0"/>
    <junction id=":C2_23_0" type="internal" x="591.36" y="599.11" incLanes=":C2_19_0 D2C2_0 D2C2_1 D2C2_2" intLanes=":C2_1_0 :C2_1_1 :C2_1_2 :C2_4_0 :C2_5_0 :C2_6_0 :C2_6_1 :C2_6_2 :C2_11_0 :C2_11_1 :C2_11_2 :C2_14_0"/>
    <junction id=":C3_19_0" type="internal" x="599.58" y="806.57" incLanes=":C3_4_0 C2C3_0 C2C3_1" intLanes=":C3_6_0 :C3_6_1 :C3_6_2 :C3_9_0 :C3_10_0 :C3_11_0 :C3_11_1 :C3_15_0 :C3_15_1 :C3_15_2 :C3_18_0"/>
    <junction id=":C3_20_0" type="internal" x="608.64" y="800.89" incLanes=":C3_9_0 B3C3_0 B3C3_1 B3C3_2" intLanes=":C3_1_0 :C3_1_1 :C3_1_2 :C3_4_0 :C3_11_0 :C3_11_1 :C3_13_0 :C3_14_0 :C3_15_0 :C3_15_1 :C3_15_2"/>
    <junction id=":C3_21_0" type="internal" x="600.89" y="791.36" incLanes=":C3_13_0 top2C3_0 top2C3_1 top2C3_2" intLanes=":C3_0_0 :C3_1_0 :C3_1_1 :C3_1_2 :C3_6_0 :C3_6_1 :C3_6_2 :C3_9_0 :C3_15_0 :C3_15_1 :C3_15_2 :C3_18_0"/>
    <junction id=":C3_22_0" type="internal" x="591.36" y="799.11" incLanes=":C3_18_0 D3C3_0 D3C3_1 D3C3_2" intLanes=":C3_1_0 :C3_1_1 :C3_1_2 :C3_4_0 :C3_5_0 :C3_6_0 :C3_6_1 :C3_6_2 :C3_11_0 :C3_11_1 :C3_13_0"/>
    <junction id=":D0_18_0" type="internal" x="799.11" y="208.64" incLanes=":D0_3_0 bottom3D0_0 bottom3D0_1 bottom3D0_2" intLanes=":D0_5_0 :D0_5_1 :D0_5_2 :D0_8_0 :D0_9_0 :D0_10_0 :D0_10_1 :D0_10_2 :D0_15_0 :D0_15_1 :D0_17_0"/>
    <junction id=":D0_19_0" type="internal" x="806.57" y="200.42" incLanes=":D0_8_0 C0D0_0 C0D0_1" intLanes=":D0_1_0 :D0_1_1 :D0_3_0 :D0_10_0 :D0_10_1 :D0_10_2 :D0_13_0 :D0_14_0 :D0_15_0 :D0_15_1"/>
    <junction id=":D0_20_0" type="internal" x="800.42" y="193.43" incLanes=":D0_13_0 D1D0_0 D1D0_1" intLanes=":D0_0_0 :D0_1_0 :D0_1_1 :D0_5_0 :D0_5_1 :D0_5_2 :D0_8_0 :D0_15_0 :D0_15_1 :D0_17_0"/>
    <junction id=":D0_21_0" type="internal" x="791.36" y="199.11" incLanes=":D0_17_0 right0D0_0 right0D0_1 right0D0_2" intLanes=":D0_1_0 :D0_1_1 :D0_3_0 :D0_4_0 :D0_5_0 :D0_5_1 :D0_5_2 :D0_10_0 :D0_10_1 :D0_10_2 :D0_13_0"/>
    <junction id=":D1_19_0" type="internal" x="799.11" y="408.64" incLanes=":D1_4_0 D0D1_0 D0D1_1 D0D1_2" intLanes=":D1_6_0 :D1_6_1 :D1_6_2 :D1_9_0 :D1_10_0 :D1_11_0 :D1_11_1 :D1_11_2 :D1_16_0 :D1_16_1 :D1_18_0"/>
    <junction id=":D1_20_0" type="internal" x="806.57" y="400.42" incLanes=":D1_9_0 C1D1_0 C1D1_1" intLanes=":D1_1_0 :D1_1_1 :D1_1_2 :D1_4_0 :D1_11_0 :D1_11_1 :D1_11_2 :D1_14_0 :D1_15_0 :D1_16_0 :D1_16_1"/>
    <junction id=":D1_21_0" type="internal" x="800.89" y="391.36" incLanes=":D1_14_0 D2D1_0 D2D1_1 D2D1_2" intLanes=":D1_0_0 :D1_1_0 :D1_1_1 :D1_1_2 :D1_6_0 :D1_6_1 :D1_6_2 :D1_9_0 :D1_16_0 :D1_16_1 :D1_18_0"/>
    <junction id=":D1_22_0" type="internal" x="791.36" y="399.11" incLanes=":D1_18_0 right1D1_0 right1D1_1 right1D1_2" intLanes=":D1_1_0 :D1_1_1 :D1_1_2 :D1_4_0 :D1_5_0 :D1_6_0 :D1_6_1 :D1_6_2 :D1_11_0 :D1_11_1 :D1_11_2 :D1_14_0"/>
    <junction id=":D2_19_0" type="internal" x="799.11" y="608.64" incLanes=":D2_4_0 D1D2_0 D1D2_1 D1D2_2" intLanes=":D2_6_0 :D2_6_1 :D2_6_2 :D2_9_0 :D2_10_0 :D2_11_0 :D2_11_1 :D2_11_2 :D2_16_0 :D2_16_1 :D2_18_0"/>
    <junction id=":D2_20_0" type="internal" x="806.57" y="600.42" incLanes=":D2_9_0 C2D2_0 C2D2_1" intLanes=":D2_1_0 :D2_1_1 :D2_1_2 :D2_4_0 :D2_11_0 :D2_11_1 :D2_11_2 :D2_14_0 :D2_15_0 :D2_16_0 :D2_16_1"/>
    <junction id=":D2_21_0" type="internal" x="800.89" y="591.36" incLanes=":D2_14_0 D3D2_0 D3D2_1 D3D2_2" intLanes=":D2_0_0 :D2_1_0 :D2_1_1 :D2_1_2 :D2_6_0 :D2_6_1 :D2_6_2 :D2_9_0 :D2_16_0 :D2_16_1 :D2_18_0"/>
    <junction id=":D2_22_0" type="internal" x="791.36" y="599.11" incLanes=":D2_18_0 right2D2_0 right2D2_1 right2D2_2" intLanes=":D2_1_0 :D2_1_1 :D2_1_2 :D2_4_0 :D2_5_0 :D2_6_0 :D2_6_1 :D2_6_2 :D2_11_0 :D2_11_1 :D2_11_2 :D2_14_0"/>
    <junction id=":D3_18_0" type="internal" x="799.58" y="806.57" incLanes=":D3_4_0 D2D3_0 D2D3_1" intLanes=":D3_6_0 :D3_6_1 :D3_6_2 :D3_9_0 :D3_10_0 :D3_11_0 :D3_11_1 :D3_15_0 :D3_15_1 :D3_17_0"/>
    <junction id=":D3_19_0" type="internal" x="806.57" y="800.42" incLanes=":D3_9_0 C3D3_0 C3D3_1" intLanes=":D3_1_0 :D3_1_1 :D3_1_2 :D3_4_0 :D3_11_0 :D3_11_1 :D3_13_0 :D3_14_0 :D3_15_0 :D3_15_1"/>
    <junction id=":D3_20_0" type="internal" x="800.89" y="791.36" incLanes=":D3_13_0 top3D3_0 top3D3_1 top3D3_2" intLanes=":D3_0_0 :D3_1_0 :D3_1_1 :D3_1_2 :D3_6_0 :D3_6_1 :D3_6_2 :D3_9_0 :D3_15_0 :D3_15_1 :D3_17_0"/>
    <junction id=":D3_21_0" type="internal" x="791.36" y="799.11" incLanes=":D3_17_0 right3D3_0 right3D3_1 right3D3_2" intLanes=":D3_1_0 :D3_1_1 :D3_1_2 :D3_4_0 :D3_5_0 :D3_6_0 :D3_6_1 :D3_6_2 :D3_11_0 :D3_11_1 :D3_13_0"/>

    <connection from="A0A1" to="A1B1" fromLane="0" toLane="0" via=":A1_9_0" tl="A1" linkIndex="9" dir="r" state="O"/>
    <connection from="A0A1" to="A1A2" fromLane="0" toLane="0" via=":A1_10_0" tl="A1" linkIndex="10" dir="s" state="O"/>
    <connection from="A0A1" to="A1A2" fromLane="1" toLane="1" via=":A1_10_1" tl="A1" linkIndex="11" dir="s" state="O"/>
    <connection from="A0A1" to="A1A2" fromLane="2" toLane="2" via=":A1_10_2" tl="A1" linkIndex="12" dir="s" state="O"/>
    <connection from="A0A1" to="A1left1" fromLane="2" toLane="1" via=":A1_13_0" tl="A1" linkIndex="13" dir="l" state="o"/>
    <connection from="A0B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_14_0" tl="B0" linkIndex="14" dir="r" state="o"/>
    <connection from="A0B0" to="B0C0" fromLane="0" toLane="0" via=":B0_15_0" tl="B0" linkIndex="15" dir="s" state="o"/>
    <connection from="A0B0" to="B0C0" fromLane="1" toLane="1" via=":B0_15_1" tl="B0" linkIndex="16" dir="s" state="o"/>
    <connection from="A0B0" to="B0C0" fromLane="2" toLane="2" via=":B0_15_2" tl="B0" linkIndex="17" dir="s" state="o"/>
    <connection from="A0B0" to="B0B1" fromLane="2" toLane="2" via=":B0_18_0" tl="B0" linkIndex="18" dir="l" state="o"/>
    <connection from="A1A0" to="A0left0" fromLane="0" toLane="0" via=":A0_0_0" tl="A0" linkIndex="0" dir="r" state="O"/>
    <connection from="A1A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_1_0" tl="A0" linkIndex="1" dir="s" state="O"/>
    <connection from="A1A0" to="A0bottom0" fromLane="1" toLane="1" via=":A0_1_1" tl="A0" linkIndex="2" dir="s" state="O"/>
    <connection from="A1A0" to="A0B0" fromLane="2" toLane="2" via=":A0_3_0" tl="A0" linkIndex="3" dir="l" state="o"/>
    <connection from="A1A2" to="A2B2" fromLane="0" toLane="0" via=":A2_9_0" tl="A2" linkIndex="9" dir="r" state="O"/>
    <connection from="A1A2" to="A2A3" fromLane="0" toLane="0" via=":A2_10_0" tl="A2" linkIndex="10" dir="s" state="O"/>
    <connection from="A1A2" to="A2A3" fromLane="1" toLane="1" via=":A2_10_1" tl="A2" linkIndex="11" dir="s" state="O"/>
    <connection from="A1A2" to="A2A3" fromLane="2" toLane="2" via=":A2_10_2" tl="A2" linkIndex="12" dir="s" state="O"/>
    <connection from="A1A2" to="A2left2" fromLane="2" toLane="1" via=":A2_13_0" tl="A2" linkIndex="13" dir="l" state="o"/>
    <connection from="A1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_15_0" tl="B1" linkIndex="15" dir="r" state="o"/>
    <connection from="A1B1" to="B1C1" fromLane="0" toLane="0" via=":B1_16_0" tl="B1" linkIndex="16" dir="s" state="o"/>
    <connection from="A1B1" to="B1C1" fromLane="1" toLane="1" via=":B1_16_1" tl="B1" linkIndex="17" dir="s" state="o"/>
    <connection from="A1B1" to="B1C1" fromLane="2" toLane="2" via=":B1_16_2" tl="B1" linkIndex="18" dir="s" state="o"/>
    <connection from="A1B1" to="B1B2" fromLane="2" toLane="2" via=":B1_19_0" tl="B1" linkIndex="19" dir="l" state="o"/>
    <connection from="A2A1" to="A1left1" fromLane="0" toLane="0" via=":A1_0_0" tl="A1" linkIndex="0" dir="r" state="O"/>
    <connection from="A2A1" to="A1A0" fromLane="0" toLane="0" via=":A1_1_0" tl="A1" linkIndex="1" dir="s" state="O"/>
    <connection from="A2A1" to="A1A0" fromLane="1" toLane="1" via=":A1_1_1" tl="A1" linkIndex="2" dir="s" state="O"/>
    <connection from="A2A1" to="A1A0" fromLane="2" toLane="2" via=":A1_1_2" tl="A1" linkIndex="3" dir="s" state="O"/>
    <connection from="A2A1" to="A1B1" fromLane="2" toLane="2" via=":A1_4_0" tl="A1" linkIndex="4" dir="l" state="o"/>
    <connection from="A2A3" to="A3B3" fromLane="0" toLane="0" via=":A3_9_0" tl="A3" linkIndex="9" dir="r" state="O"/>
    <connection from="A2A3" to="A3top0" fromLane="0" toLane="0" via=":A3_10_0" tl="A3" linkIndex="10" dir="s" state="O"/>
    <connection from="A2A3" to="A3top0" fromLane="1" toLane="1" via=":A3_10_1" tl="A3" linkIndex="11" dir="s" state="O"/>
    <connection from="A2A3" to="A3left3" fromLane="2" toLane="1" via=":A3_12_0" tl="A3" linkIndex="12" dir="l" state="o"/>
    <connection from="A2B2" to="B2B1" fromLane="0" toLane="0" via=":B2_15_0" tl="B2" linkIndex="15" dir="r" state="o"/>
    <connection from="A2B2" to="B2C2" fromLane="0" toLane="0" via=":B2_16_0" tl="B2" linkIndex="16" dir="s" state="o"/>
    <connection from="A2B2" to="B2C2" fromLane="1" toLane="1" via=":B2_16_1" tl="B2" linkIndex="17" dir="s" state="o"/>
    <connection from="A2B2" to="B2C2" fromLane="2" toLane="2" via=":B2_16_2" tl="B2" linkIndex="18" dir="s" state="o"/>
    <connection from="A2B2" to="B2B3" fromLane="2" toLane="2" via=":B2_19_0" tl="B2" linkIndex="19" dir="l" state="o"/>
    <connection from="A3A2" to="A2left2" fromLane="0" toLane="0" via=":A2_0_0" tl="A2" linkIndex="0" dir="r" state="O"/>
    <connection from="A3A2" to="A2A1" fromLane="0" toLane="0" via=":A2_1_0" tl="A2" linkIndex="1" dir="s" state="O"/>
    <connection from="A3A2" to="A2A1" fromLane="1" toLane="1" via=":A2_1_1" tl="A2" linkIndex="2" dir="s" state="O"/>
    <connection from="A3A2" to="A2A1" fromLane="2" toLane="2" via=":A2_1_2" tl="A2" linkIndex="3" dir="s" state="O"/>
    <connection from="A3A2" to="A2B2" fromLane="2" toLane="2" via=":A2_4_0" tl="A2" linkIndex="4" dir="l" state="o"/>
    <connection from="A3B3" to="B3B2" fromLane="0" toLane="0" via=":B3_14_0" tl="B3" linkIndex="14" dir="r" state="o"/>
    <connection from="A3B3" to="B3C3" fromLane="0" toLane="0" via=":B3_15_0" tl="B3" linkIndex="15" dir="s" state="o"/>
    <connection from="A3B3" to="B3C3" fromLane="1" toLane="1" via=":B3_15_1" tl="B3" linkIndex="16" dir="s" state="o"/>
    <connection from="A3B3" to="B3C3" fromLane="2" toLane="2" via=":B3_15_2" tl="B3" linkIndex="17" dir="s" state="o"/>
    <connection from="A3B3" to="B3top1" fromLane="2" toLane="1" via=":B3_18_0" tl="B3" linkIndex="18" dir="l" state="o"/>
    <connection from="B0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_4_0" tl="A0" linkIndex="4" dir="r" state="o"/>
    <connection from="B0A0" to="A0left0" fromLane="0" toLane="0" via=":A0_5_0" tl="A0" linkIndex="5" dir="s" state="o"/>
    <connection from="B0A0" to="A0left0" fromLane="1" toLane="1" via=":A0_5_1" tl="A0" linkIndex="6" dir="s" state="o"/>
    <connection from="B0A0" to="A0bottom0" fromLane="2" toLane="1" via=":A0_7_0" tl="A0" linkIndex="7" dir="l" state="o"/>
    <connection from="B0B1" to="B1C1" fromLane="0" toLane="0" via=":B1_10_0" tl="B1" linkIndex="10" dir="r" state="O"/>
    <connection from="B0B1" to="B1B2" fromLane="0" toLane="0" via=":B1_11_0" tl="B1" linkIndex="11" dir="s" state="O"/>
    <connection from="B0B1" to="B1B2" fromLane="1" toLane="1" via=":B1_11_1" tl="B1" linkIndex="12" dir="s" state="O"/>
    <connection from="B0B1" to="B1B2" fromLane="2" toLane="2" via=":B1_11_2" tl="B1" linkIndex="13" dir="s" state="O"/>
    <connection from="B0B1" to="B1A1" fromLane="2" toLane="2" via=":B1_14_0" tl="B1" linkIndex="14" dir="l" state="o"/>
    <connection from="B0C0" to="C0bottom2" fromLane="0" toLane="0" via=":C0_14_0" tl="C0" linkIndex="14" dir="r" state="o"/>
    <connection from="B0C0" to="C0D0" fromLane="0" toLane="0" via=":C0_15_0" tl="C0" linkIndex="15" dir="s" state="o"/>
    <connection from="B0C0" to="C0D0" fromLane="1" toLane="1" via=":C0_15_1" tl="C0" linkIndex="16" dir="s" state="o"/>
    <connection from="B0C0" to="C0D0" fromLane="2" toLane="2" via=":C0_15_2" tl="C0" linkIndex="17" dir="s" state="o"/>
    <connection from="B0C0" to="C0C1" fromLane="2" toLane="2" via=":C0_18_0" tl="C0" linkIndex="18" dir="l" state="o"/>
    <connection from="B1A1" to="A1A2" fromLane="0" toLane="0" via=":A1_5_0" tl="A1" linkIndex="5" dir="r" state="o"/>
    <connection from="B1A1" to="A1left1" fromLane="0" toLane="0" via=":A1_6_0" tl="A1" linkIndex="6" dir="s" state="o"/>
    <connection from="B1A1" to="A1left1" fromLane="1" toLane="1" via=":A1_6_1" tl="A1" linkIndex="7" dir="s" state="o"/>
    <connection from="B1A1" to="A1A0" fromLane="2" toLane="2" via=":A1_8_0" tl="A1" linkIndex="8" dir="l" state="o"/>
    <connection from="B1B0" to="B0A0" fromLane="0" toLane="0" via=":B0_0_0" tl="B0" linkIndex="0" dir="r" state="O"/>
    <connection from="B1B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_1_0" tl="B0" linkIndex="1" dir="s" state="O"/>
    <connection from="B1B0" to="B0bottom1" fromLane="1" toLane="1" via=":B0_1_1" tl="B0" linkIndex="2" dir="s" state="O"/>
    <connection from="B1B0" to="B0C0" fromLane="2" toLane="2" via=":B0_3_0" tl="B0" linkIndex="3" dir="l" state="o"/>
    <connection from="B1B2" to="B2C2" fromLane="0" toLane="0" via=":B2_10_0" tl="B2" linkIndex="10" dir="r" state="O"/>
    <connection from="B1B2" to="B2B3" fromLane="0" toLane="0" via=":B2_11_0" tl="B2" linkIndex="11" dir="s" state="O"/>
    <connection from="B1B2" to="B2B3" fromLane="1" toLane="1" via=":B2_11_1" tl="B2" linkIndex="12" dir="s" state="O"/>
    <connection from="B1B2" to="B2B3" fromLane="2" toLane="2" via=":B2_11_2" tl="B2" linkIndex="13" dir="s" state="O"/>
    <connection from="B1B2" to="B2A2" fromLane="2" toLane="2" via=":B2_14_0" tl="B2" linkIndex="14" dir="l" state="o"/>
    <connection from="B1C1" to="C1C0" fromLane="0" toLane="0" via=":C1_15_0" tl="C1" linkIndex="15" dir="r" state="o"/>
    <connection from="B1C1" to="C1D1" fromLane="0" toLane="0" via=":C1_16_0" tl="C1" linkIndex="16" dir="s" state="o"/>
    <connection from="B1C1" to="C1D1" fromLane="1" toLane="1" via=":C1_16_1" tl="C1" linkIndex="17" dir="s" state="o"/>
    <connection from="B1C1" to="C1D1" fromLane="2" toLane="2" via=":C1_16_2" tl="C1" linkIndex="18" dir="s" state="o"/>
    <connection from="B1C1" to="C1C2" fromLane="2" toLane="2" via=":C1_19_0" tl="C1" linkIndex="19" dir="l" state="o"/>
    <connection from="B2A2" to="A2A3" fromLane="0" toLane="0" via=":A2_5_0" tl="A2" linkIndex="5" dir="r" state="o"/>
    <connection from="B2A2" to="A2left2" fromLane="0" toLane="0" via=":A2_6_0" tl="A2" linkIndex="6" dir="s" state="o"/>
    <connection from="B2A2" to="A2left2" fromLane="1" toLane="1" via=":A2_6_1" tl="A2" linkIndex="7" dir="s" state="o"/>
    <connection from="B2A2" to="A2A1" fromLane="2" toLane="2" via=":A2_8_0" tl="A2" linkIndex="8" dir="l" state="o"/>
    <connection from="B2B1" to="B1A1" fromLane="0" toLane="0" via=":B1_0_0" tl="B1" linkIndex="0" dir="r" state="O"/>
    <connection from="B2B1" to="B1B0" fromLane="0" toLane="0" via=":B1_1_0" tl="B1" linkIndex="1" dir="s" state="O"/>
    <connection from="B2B1" to="B1B0" fromLane="1" toLane="1" via=":B1_1_1" tl="B1" linkIndex="2" dir="s" state="O"/>
    <connection from="B2B1" to="B1B0" fromLane="2" toLane="2" via=":B1_1_2" tl="B1" linkIndex="3" dir="s" state="O"/>
    <connection from="B2B1" to="B1C1" fromLane="2" toLane="2" via=":B1_4_0" tl="B1" linkIndex="4" dir="l" state="o"/>
    <connection from="B2B3" to="B3C3" fromLane="0" toLane="0" via=":B3_10_0" tl="B3" linkIndex="10" dir="r" state="O"/>
    <connection from="B2B3" to="B3top1" fromLane="0" toLane="0" via=":B3_11_0" tl="B3" linkIndex="11" dir="s" state="O"/>
    <connection from="B2B3" to="B3top1" fromLane="1" toLane="1" via=":B3_11_1" tl="B3" linkIndex="12" dir="s" state="O"/>
    <connection from="B2B3" to="B3A3" fromLane="2" toLane="2" via=":B3_13_0" tl="B3" linkIndex="13" dir="l" state="o"/>
    <connection from="B2C2" to="C2C1" fromLane="0" toLane="0" via=":C2_15_0" tl="C2" linkIndex="15" dir="r" state="o"/>
    <connection from="B2C2" to="C2D2" fromLane="0" toLane="0" via=":C2_16_0" tl="C2" linkIndex="16" dir="s" state="o"/>
    <connection from="B2C2" to="C2D2" fromLane="1" toLane="1" via=":C2_16_1" tl="C2" linkIndex="17" dir="s" state="o"/>
    <connection from="B2C2" to="C2D2" fromLane="2" toLane="2" via=":C2_16_2" tl="C2" linkIndex="18" dir="s" state="o"/>
    <connection from="B2C2" to="C2C3" fromLane="2" toLane="2" via=":C2_19_0" tl="C2" linkIndex="19" dir="l" state="o"/>
    <connection from="B3A3" to="A3top0" fromLane="0" toLane="0" via=":A3_5_0" tl="A3" linkIndex="5" dir="r" state="o"/>
    <connection from="B3A3" to="A3left3" fromLane="0" toLane="0" via=":A3_6_0" tl="A3" linkIndex="6" dir="s" state="o"/>
    <connection from="B3A3" to="A3left3" fromLane="1" toLane="1" via=":A3_6_1" tl="A3" linkIndex="7" dir="s" state="o"/>
    <connection from="B3A3" to="A3A2" fromLane="2" toLane="2" via=":A3_8_0" tl="A3" linkIndex="8" dir="l" state="o"/>
    <connection from="B3B2" to="B2A2" fromLane="0" toLane="0" via=":B2_0_0" tl="B2" linkIndex="0" dir="r" state="O"/>
    <connection from="B3B2" to="B2B1" fromLane="0" toLane="0" via=":B2_1_0" tl="B2" linkIndex="1" dir="s" state="O"/>
    <connection from="B3B2" to="B2B1" fromLane="1" toLane="1" via=":B2_1_1" tl="B2" linkIndex="2" dir="s" state="O"/>
    <connection from="B3B2" to="B2B1" fromLane="2" toLane="2" via=":B2_1_2" tl="B2" linkIndex="3" dir="s" state="O"/>
    <connection from="B3B2" to="B2C2" fromLane="2" toLane="2" via=":B2_4_0" tl="B2" linkIndex="4" dir="l" state="o"/>
    <connection from="B3C3" to="C3C2" fromLane="0" toLane="0" via=":C3_14_0" tl="C3" linkIndex="14" dir="r" state="o"/>
    <connection from="B3C3" to="C3D3" fromLane="0" toLane="0" via=":C3_15_0" tl="C3" linkIndex="15" dir="s" state="o"/>
    <connection from="B3C3" to="C3D3" fromLane="1" toLane="1" via=":C3_15_1" tl="C3" linkIndex="16" dir="s" state="o"/>
    <connection from="B3C3" to="C3D3" fromLane="2" toLane="2" via=":C3_15_2" tl="C3" linkIndex="17" dir="s" state="o"/>
    <connection from="B3C3" to="C3top2" fromLane="2" toLane="1" via=":C3_18_0" tl="C3" linkIndex="18" dir="l" state="o"/>
    <connection from="C0B0" to="B0B1" fromLane="0" toLane="0" via=":B0_4_0" tl="B0" linkIndex="4" dir="r" state="o"/>
    <connection from="C0B0" to="B0A0" fromLane="0" toLane="0" via=":B0_5_0" tl="B0" linkIndex="5" dir="s" state="o"/>
    <connection from="C0B0" to="B0A0" fromLane="1" toLane="1" via=":B0_5_1" tl="B0" linkIndex="6" dir="s" state="o"/>
    <connection from="C0B0" to="B0A0" fromLane="2" toLane="2" via=":B0_5_2" tl="B0" linkIndex="7" dir="s" state="o"/>
    <connection from="C0B0" to="B0bottom1" fromLane="2" toLane="1" via=":B0_8_0" tl="B0" linkIndex="8" dir="l" state="o"/>
    <connection from="C0C1" to="C1D1" fromLane="0" toLane="0" via=":C1_10_0" tl="C1" linkIndex="10" dir="r" state="O"/>
    <connection from="C0C1" to="C1C2" fromLane="0" toLane="0" via=":C1_11_0" tl="C1" linkIndex="11" dir="s" state="O"/>
    <connection from="C0C1" to="C1C2" fromLane="1" toLane="1" via=":C1_11_1" tl="C1" linkIndex="12" dir="s" state="O"/>
    <connection from="C0C1" to="C1C2" fromLane="2" toLane="2" via=":C1_11_2" tl="C1" linkIndex="13" dir="s" state="O"/>
    <connection from="C0C1" to="C1B1" fromLane="2" toLane="2" via=":C1_14_0" tl="C1" linkIndex="14" dir="l" state="o"/>
    <connection from="C0D0" to="D0bottom3" fromLane="0" toLane="0" via=":D0_14_0" tl="D0" linkIndex="14" dir="r" state="o"/>
    <connection from="C0D0" to="D0right0" fromLane="0" toLane="0" via=":D0_15_0" tl="D0" linkIndex="15" dir="s" state="o"/>
    <connection from="C0D0" to="D0right0" fromLane="1" toLane="1" via=":D0_15_1" tl="D0" linkIndex="16" dir="s" state="o"/>
    <connection from="C0D0" to="D0D1" fromLane="2" toLane="2" via=":D0_17_0" tl="D0" linkIndex="17" dir="l" state="o"/>
    <connection from="C1B1" to="B1B2" fromLane="0" toLane="0" via=":B1_5_0" tl="B1" linkIndex="5" dir="r" state="o"/>
    <connection from="C1B1" to="B1A1" fromLane="0" toLane="0" via=":B1_6_0" tl="B1" linkIndex="6" dir="s" state="o"/>
    <connection from="C1B1" to="B1A1" fromLane="1" toLane="1" via=":B1_6_1" tl="B1" linkIndex="7" dir="s" state="o"/>
    <connection from="C1B1" to="B1A1" fromLane="2" toLane="2" via=":B1_6_2" tl="B1" linkIndex="8" dir="s" state="o"/>
    <connection from="C1B1" to="B1B0" fromLane="2" toLane="2" via=":B1_9_0" tl="B1" linkIndex="9" dir="l" state="o"/>
    <connection from="C1C0" to="C0B0" fromLane="0" toLane="0" via=":C0_0_0" tl="C0" linkIndex="0" dir="r" state="O"/>
    <connection from="C1C0" to="C0bottom2" fromLane="0" toLane="0" via=":C0_1_0" tl="C0" linkIndex="1" dir="s" state="O"/>
    <connection from="C1C0" to="C0bottom2" fromLane="1" toLane="1" via=":C0_1_1" tl="C0" linkIndex="2" dir="s" state="O"/>
    <connection from="C1C0" to="C0D0" fromLane="2" toLane="2" via=":C0_3_0" tl="C0" linkIndex="3" dir="l" state="o"/>
    <connection from="C1C2" to="C2D2" fromLane="0" toLane="0" via=":C2_10_0" tl="C2" linkIndex="10" dir="r" state="O"/>
    <connection from="C1C2" to="C2C3" fromLane="0" toLane="0" via=":C2_11_0" tl="C2" linkIndex="11" dir="s" state="O"/>
    <connection from="C1C2" to="C2C3" fromLane="1" toLane="1" via=":C2_11_1" tl="C2" linkIndex="12" dir="s" state="O"/>
    <connection from="C1C2" to="C2C3" fromLane="2" toLane="2" via=":C2_11_2" tl="C2" linkIndex="13" dir="s" state="O"/>
    <connection from="C1C2" to="C2B2" fromLane="2" toLane="2" via=":C2_14_0" tl="C2" linkIndex="14" dir="l" state="o"/>
    <connection from="C1D1" to="D1D0" fromLane="0" toLane="0" via=":D1_15_0" tl="D1" linkIndex="15" dir="r" state="o"/>
    <connection from="C1D1" to="D1right1" fromLane="0" toLane="0" via=":D1_16_0" tl="D1" linkIndex="16" dir="s" state="o"/>
    <connection from="C1D1" to="D1right1" fromLane="1" toLane="1" via=":D1_16_1" tl="D1" linkIndex="17" dir="s" state="o"/>
    <connection from="C1D1" to="D1D2" fromLane="2" toLane="2" via=":D1_18_0" tl="D1" linkIndex="18" dir="l" state="o"/>
    <connection from="C2B2" to="B2B3" fromLane="0" toLane="0" via=":B2_5_0" tl="B2" linkIndex="5" dir="r" state="o"/>
    <connection from="C2B2" to="B2A2" fromLane="0" toLane="0" via=":B2_6_0" tl="B2" linkIndex="6" dir="s" state="o"/>
    <connection from="C2B2" to="B2A2" fromLane="1" toLane="1" via=":B2_6_1" tl="B2" linkIndex="7" dir="s" state="o"/>
    <connection from="C2B2" to="B2A2" fromLane="2" toLane="2" via=":B2_6_2" tl="B2" linkIndex="8" dir="s" state="o"/>
    <connection from="C2B2" to="B2B1" fromLane="2" toLane="2" via=":B2_9_0" tl="B2" linkIndex="9" dir="l" state="o"/>
    <connection from="C2C1" to="C1B1" fromLane="0" toLane="0" via=":C1_0_0" tl="C1" linkIndex="0" dir="r" state="O"/>
    <connection from="C2C1" to="C1C0" fromLane="0" toLane="0" via=":C1_1_0" tl="C1" linkIndex="1" dir="s" state="O"/>
    <connection from="C2C1" to="C1C0" fromLane="1" toLane="1" via=":C1_1_1" tl="C1" linkIndex="2" dir="s" state="O"/>
    <connection from="C2C1" to="C1C0" fromLane="2" toLane="2" via=":C1_1_2" tl="C1" linkIndex="3" dir="s" state="O"/>
    <connection from="C2C1" to="C1D1" fromLane="2" toLane="2" via=":C1_4_0" tl="C1" linkIndex="4" dir="l" state="o"/>
    <connection from="C2C3" to="C3D3" fromLane="0" toLane="0" via=":C3_10_0" tl="C3" linkIndex="10" dir="r" state="O"/>
    <connection from="C2C3" to="C3top2" fromLane="0" toLane="0" via=":C3_11_0" tl="C3" linkIndex="11" dir="s" state="O"/>
    <connection from="C2C3" to="C3top2" fromLane="1" toLane="1" via=":C3_11_1" tl="C3" linkIndex="12" dir="s" state="O"/>
    <connection from="C2C3" to="C3B3" fromLane="2" toLane="2" via=":C3_13_0" tl="C3" linkIndex="13" dir="l" state="o"/>
    <connection from="C2D2" to="D2D1" fromLane="0" toLane="0" via=":D2_15_0" tl="D2" linkIndex="15" dir="r" state="o"/>
    <connection from="C2D2" to="D2right2" fromLane="0" toLane="0" via=":D2_16_0" tl="D2" linkIndex="16" dir="s" state="o"/>
    <connection from="C2D2" to="D2right2" fromLane="1" toLane="1" via=":D2_16_1" tl="D2" linkIndex="17" dir="s" state="o"/>
    <connection from="C2D2" to="D2D3" fromLane="2" toLane="2" via=":D2_18_0" tl="D2" linkIndex="18" dir="l" state="o"/>
    <connection from="C3B3" to="B3top1" fromLane="0" toLane="0" via=":B3_5_0" tl="B3" linkIndex="5" dir="r" state="o"/>
    <connection from="C3B3" to="B3A3" fromLane="0" toLane="0" via=":B3_6_0" tl="B3" linkIndex="6" dir="s" state="o"/>
    <connection from="C3B3" to="B3A3" fromLane="1" toLane="1" via=":B3_6_1" tl="B3" linkIndex="7" dir="s" state="o"/>
    <connection from="C3B3" to="B3A3" fromLane="2" toLane="2" via=":B3_6_2" tl="B3" linkIndex="8" dir="s" state="o"/>
    <connection from="C3B3" to="B3B2" fromLane="2" toLane="2" via=":B3_9_0" tl="B3" linkIndex="9" dir="l" state="o"/>
    <connection from="C3C2" to="C2B2" fromLane="0" toLane="0" via=":C2_0_0" tl="C2" linkIndex="0" dir="r" state="O"/>
    <connection from="C3C2" to="C2C1" fromLane="0" toLane="0" via=":C2_1_0" tl="C2" linkIndex="1" dir="s" state="O"/>
    <connection from="C3C2" to="C2C1" fromLane="1" toLane="1" via=":C2_1_1" tl="C2" linkIndex="2" dir="s" state="O"/>
    <connection from="C3C2" to="C2C1" fromLane="2" toLane="2" via=":C2_1_2" tl="C2" linkIndex="3" dir="s" state="O"/>
    <connection from="C3C2" to="C2D2" fromLane="2" toLane="2" via=":C2_4_0" tl="C2" linkIndex="4" dir="l" state="o"/>
    <connection from="C3D3" to="D3D2" fromLane="0" toLane="0" via=":D3_14_0" tl="D3" linkIndex="14" dir="r" state="o"/>
    <connection from="C3D3" to="D3right3" fromLane="0" toLane="0" via=":D3_15_0" tl="D3" linkIndex="15" dir="s" state="o"/>
    <connection from="C3D3" to="D3right3" fromLane="1" toLane="1" via=":D3_15_1" tl="D3" linkIndex="16" dir="s" state="o"/>
    <connection from="C3D3" to="D3top3" fromLane="2" toLane="1" via=":D3_17_0" tl="D3" linkIndex="17" dir="l" state="o"/>
    <connection from="D0C0" to="C0C1" fromLane="0" toLane="0" via=":C0_4_0" tl="C0" linkIndex="4" dir="r" state="o"/>
    <connection from="D0C0" to="C0B0" fromLane="0" toLane="0" via=":C0_5_0" tl="C0" linkIndex="5" dir="s" state="o"/>
    <connection from="D0C0" to="C0B0" fromLane="1" toLane="1" via=":C0_5_1" tl="C0" linkIndex="6" dir="s" state="o"/>
    <connection from="D0C0" to="C0B0" fromLane="2" toLane="2" via=":C0_5_2" tl="C0" linkIndex="7" dir="s" state="o"/>
    <connection from="D0C0" to="C0bottom2" fromLane="2" toLane="1" via=":C0_8_0" tl="C0" linkIndex="8" dir="l" state="o"/>
    <connection from="D0D1" to="D1right1" fromLane="0" toLane="0" via=":D1_10_0" tl="D1" linkIndex="10" dir="r" state="O"/>
    <connection from="D0D1" to="D1D2" fromLane="0" toLane="0" via=":D1_11_0" tl="D1" linkIndex="11" dir="s" state="O"/>
    <connection from="D0D1" to="D1D2" fromLane="1" toLane="1" via=":D1_11_1" tl="D1" linkIndex="12" dir="s" state="O"/>
    <connection from="D0D1" to="D1D2" fromLane="2" toLane="2" via=":D1_11_2" tl="D1" linkIndex="13" dir="s" state="O"/>
    <connection from="D0D1" to="D1C1" fromLane="2" toLane="2" via=":D1_14_0" tl="D1" linkIndex="14" dir="l" state="o"/>
    <connection from="D1C1" to="C1C2" fromLane="0" toLane="0" via=":C1_5_0" tl="C1" linkIndex="5" dir="r" state="o"/>
    <connection from="D1C1" to="C1B1" fromLane="0" toLane="0" via=":C1_6_0" tl="C1" linkIndex="6" dir="s" state="o"/>
    <connection from="D1C1" to="C1B1" fromLane="1" toLane="1" via=":C1_6_1" tl="C1" linkIndex="7" dir="s" state="o"/>
    <connection from="D1C1" to="C1B1" fromLane="2" toLane="2" via=":C1_6_2" tl="C1" linkIndex="8" dir="s" state="o"/>
    <connection from="D1C1" to="C1C0" fromLane="2" toLane="2" via=":C1_9_0" tl="C1" linkIndex="9" dir="l" state="o"/>
    <connection from="D1D0" to="D0C0" fromLane="0" toLane="0" via=":D0_0_0" tl="D0" linkIndex="0" dir="r" state="O"/>
    <connection from="D1D0" to="D0bottom3" fromLane="0" toLane="0" via=":D0_1_0" tl="D0" linkIndex="1" dir="s" state="O"/>
    <connection from="D1D0" to="D0bottom3" fromLane="1" toLane="1" via=":D0_1_1" tl="D0" linkIndex="2" dir="s" state="O"/>
    <connection from="D1D0" to="D0right0" fromLane="2" toLane="1" via=":D0_3_0" tl="D0" linkIndex="3" dir="l" state="o"/>
    <connection from="D1D2" to="D2right2" fromLane="0" toLane="0" via=":D2_10_0" tl="D2" linkIndex="10" dir="r" state="O"/>
    <connection from="D1D2" to="D2D3" fromLane="0" toLane="0" via=":D2_11_0" tl="D2" linkIndex="11" dir="s" state="O"/>
    <connection from="D1D2" to="D2D3" fromLane="1" toLane="1" via=":D2_11_1" tl="D2" linkIndex="12" dir="s" state="O"/>
    <connection from="D1D2" to="D2D3" fromLane="2" toLane="2" via=":D2_11_2" tl="D2" linkIndex="13" dir="s" state="O"/>
    <connection from="D1D2" to="D2C2" fromLane="2" toLane="2" via=":D2_14_0" tl="D2" linkIndex="14" dir="l" state="o"/>
    <connection from="D2C2" to="C2C3" fromLane="0" toLane="0" via=":C2_5_0" tl="C2" linkIndex="5" dir="r" state="o"/>
    <connection from="D2C2" to="C2B2" fromLane="0" toLane="0" via=":C2_6_0" tl="C2" linkIndex="6" dir="s" state="o"/>
    <connection from="D2C2" to="C2B2" fromLane="1" toLane="1" via=":C2_6_1" tl="C2" linkIndex="7" dir="s" state="o"/>
    <connection from="D2C2" to="C2B2" fromLane="2" toLane="2" via=":C2_6_2" tl="C2" linkIndex="8" dir="s" state="o"/>
    <connection from="D2C2" to="C2C1" fromLane="2" toLane="2" via=":C2_9_0" tl="C2" linkIndex="9" dir="l" state="o"/>
    <connection from="D2D1" to="D1C1" fromLane="0" toLane="0" via=":D1_0_0" tl="D1" linkIndex="0" dir="r" state="O"/>
    <connection from="D2D1" to="D1D0" fromLane="0" toLane="0" via=":D1_1_0" tl="D1" linkIndex="1" dir="s" state="O"/>
    <connection from="D2D1" to="D1D0" fromLane="1" toLane="1" via=":D1_1_1" tl="D1" linkIndex="2" dir="s" state="O"/>
    <connection from="D2D1" to="D1D0" fromLane="2" toLane="2" via=":D1_1_2" tl="D1" linkIndex="3" dir="s" state="O"/>
    <connection from="D2D1" to="D1right1" fromLane="2" toLane="1" via=":D1_4_0" tl="D1" linkIndex="4" dir="l" state="o"/>
    <connection from="D2D3" to="D3right3" fromLane="0" toLane="0" via=":D3_10_0" tl="D3" linkIndex="10" dir="r" state="O"/>
    <connection from="D2D3" to="D3top3" fromLane="0" toLane="0" via=":D3_11_0" tl="D3" linkIndex="11" dir="s" state="O"/>
    <connection from="D2D3" to="D3top3" fromLane="1" toLane="1" via=":D3_11_1" tl="D3" linkIndex="12" dir="s" state="O"/>
    <connection from="D2D3" to="D3C3" fromLane="2" toLane="2" via=":D3_13_0" tl="D3" linkIndex="13" dir="l" state="o"/>
    <connection from="D3C3" to="C3top2" fromLane="0" toLane="0" via=":C3_5_0" tl="C3" linkIndex="5" dir="r" state="o"/>
    <connection from="D3C3" to="C3B3" fromLane="0" toLane="0" via=":C3_6_0" tl="C3" linkIndex="6" dir="s" state="o"/>
    <connection from="D3C3" to="C3B3" fromLane="1" toLane="1" via=":C3_6_1" tl="C3" linkIndex="7" dir="s" state="o"/>
    <connection from="D3C3" to="C3B3" fromLane="2" toLane="2" via=":C3_6_2" tl="C3" linkIndex="8" dir="s" state="o"/>
    <connection from="D3C3" to="C3C2" fromLane="2" toLane="2" via=":C3_9_0" tl="C3" linkIndex="9" dir="l" state="o"/>
    <connection from="D3D2" to="D2C2" fromLane="0" toLane="0" via=":D2_0_0" tl="D2" linkIndex="0" dir="r" state="O"/>
    <connection from="D3D2" to="D2D1" fromLane="0" toLane="0" via=":D2_1_0" tl="D2" linkIndex="1" dir="s" state="O"/>
    <connection from="D3D2" to="D2D1" fromLane="1" toLane="1" via=":D2_1_1" tl="D2" linkIndex="2" dir="s" state="O"/>
    <connection from="D3D2" to="D2D1" fromLane="2" toLane="2" via=":D2_1_2" tl="D2" linkIndex="3" dir="s" state="O"/>
    <connection from="D3D2" to="D2right2" fromLane="2" toLane="1" via=":D2_4_0" tl="D2" linkIndex="4" dir="l" state="o"/>
    <connection from="bottom0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_8_0" tl="A0" linkIndex="8" dir="r" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_9_0" tl="A0" linkIndex="9" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="1" toLane="1" via=":A0_9_1" tl="A0" linkIndex="10" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="2" toLane="2" via=":A0_9_2" tl="A0" linkIndex="11" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0left0" fromLane="2" toLane="1" via=":A0_12_0" tl="A0" linkIndex="12" dir="l" state="o"/>
    <connection from="bottom1B0" to="B0C0" fromLane="0" toLane="0" via=":B0_9_0" tl="B0" linkIndex="9" dir="r" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="0" toLane="0" via=":B0_10_0" tl="B0" linkIndex="10" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="1" toLane="1" via=":B0_10_1" tl="B0" linkIndex="11" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="2" toLane="2" via=":B0_10_2" tl="B0" linkIndex="12" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0A0" fromLane="2" toLane="2" via=":B0_13_0" tl="B0" linkIndex="13" dir="l" state="o"/>
    <connection from="bottom2C0" to="C0D0" fromLane="0" toLane="0" via=":C0_9_0" tl="C0" linkIndex="9" dir="r" state="O"/>
    <connection from="bottom2C0" to="C0C1" fromLane="0" toLane="0" via=":C0_10_0" tl="C0" linkIndex="10" dir="s" state="O"/>
    <connection from="bottom2C0" to="C0C1" fromLane="1" toLane="1" via=":C0_10_1" tl="C0" linkIndex="11" dir="s" state="O"/>
    <connection from="bottom2C0" to="C0C1" fromLane="2" toLane="2" via=":C0_10_2" tl="C0" linkIndex="12" dir="s" state="O"/>
    <connection from="bottom2C0" to="C0B0" fromLane="2" toLane="2" via=":C0_13_0" tl="C0" linkIndex="13" dir="l" state="o"/>
    <connection from="bottom3D0" to="D0right0" fromLane="0" toLane="0" via=":D0_9_0" tl="D0" linkIndex="9" dir="r" state="O"/>
    <connection from="bottom3D0" to="D0D1" fromLane="0" toLane="0" via=":D0_10_0" tl="D0" linkIndex="10" dir="s" state="O"/>
    <connection from="bottom3D0" to="D0D1" fromLane="1" toLane="1" via=":D0_10_1" tl="D0" linkIndex="11" dir="s" state="O"/>
    <connection from="bottom3D0" to="D0D1" fromLane="2" toLane="2" via=":D0_10_2" tl="D0" linkIndex="12" dir="s" state="O"/>
    <connection from="bottom3D0" to="D0C0" fromLane="2" toLane="2" via=":D0_13_0" tl="D0" linkIndex="13" dir="l" state="o"/>
    <connection from="left0A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_13_0" tl="A0" linkIndex="13" dir="r" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_14_0" tl="A0" linkIndex="14" dir="s" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="1" toLane="1" via=":A0_14_1" tl="A0" linkIndex="15" dir="s" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="2" toLane="2" via=":A0_14_2" tl="A0" linkIndex="16" dir="s" state="o"/>
    <connection from="left0A0" to="A0A1" fromLane="2" toLane="2" via=":A0_17_0" tl="A0" linkIndex="17" dir="l" state="o"/>
    <connection from="left1A1" to="A1A0" fromLane="0" toLane="0" via=":A1_14_0" tl="A1" linkIndex="14" dir="r" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="0" toLane="0" via=":A1_15_0" tl="A1" linkIndex="15" dir="s" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="1" toLane="1" via=":A1_15_1" tl="A1" linkIndex="16" dir="s" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="2" toLane="2" via=":A1_15_2" tl="A1" linkIndex="17" dir="s" state="o"/>
    <connection from="left1A1" to="A1A2" fromLane="2" toLane="2" via=":A1_18_0" tl="A1" linkIndex="18" dir="l" state="o"/>
    <connection from="left2A2" to="A2A1" fromLane="0" toLane="0" via=":A2_14_0" tl="A2" linkIndex="14" dir="r" state="o"/>
    <connection from="left2A2" to="A2B2" fromLane="0" toLane="0" via=":A2_15_0" tl="A2" linkIndex="15" dir="s" state="o"/>
    <connection from="left2A2" to="A2B2" fromLane="1" toLane="1" via=":A2_15_1" tl="A2" linkIndex="16" dir="s" state="o"/>
    <connection from="left2A2" to="A2B2" fromLane="2" toLane="2" via=":A2_15_2" tl="A2" linkIndex="17" dir="s" state="o"/>
    <connection from="left2A2" to="A2A3" fromLane="2" toLane="2" via=":A2_18_0" tl="A2" linkIndex="18" dir="l" state="o"/>
    <connection from="left3A3" to="A3A2" fromLane="0" toLane="0" via=":A3_13_0" tl="A3" linkIndex="13" dir="r" state="o"/>
    <connection from="left3A3" to="A3B3" fromLane="0" toLane="0" via=":A3_14_0" tl="A3" linkIndex="14" dir="s" state="o"/>
    <connection from="left3A3" to="A3B3" fromLane="1" toLane="1" via=":A3_14_1" tl="A3" linkIndex="15" dir="s" state="o"/>
    <connection from="left3A3" to="A3B3" fromLane="2" toLane="2" via=":A3_14_2" tl="A3" linkIndex="16" dir="s" state="o"/>
    <connection from="left3A3" to="A3top0" fromLane="2" toLane="1" via=":A3_17_0" tl="A3" linkIndex="17" dir="l" state="o"/>
    <connection from="right0D0" to="D0D1" fromLane="0" toLane="0" via=":D0_4_0" tl="D0" linkIndex="4" dir="r" state="o"/>
    <connection from="right0D0" to="D0C0" fromLane="0" toLane="0" via=":D0_5_0" tl="D0" linkIndex="5" dir="s" state="o"/>
    <connection from="right0D0" to="D0C0" fromLane="1" toLane="1" via=":D0_5_1" tl="D0" linkIndex="6" dir="s" state="o"/>
    <connection from="right0D0" to="D0C0" fromLane="2" toLane="2" via=":D0_5_2" tl="D0" linkIndex="7" dir="s" state="o"/>
    <connection from="right0D0" to="D0bottom3" fromLane="2" toLane="1" via=":D0_8_0" tl="D0" linkIndex="8" dir="l" state="o"/>
    <connection from="right1D1" to="D1D2" fromLane="0" toLane="0" via=":D1_5_0" tl="D1" linkIndex="5" dir="r" state="o"/>
    <connection from="right1D1" to="D1C1" fromLane="0" toLane="0" via=":D1_6_0" tl="D1" linkIndex="6" dir="s" state="o"/>
    <connection from="right1D1" to="D1C1" fromLane="1" toLane="1" via=":D1_6_1" tl="D1" linkIndex="7" dir="s" state="o"/>
    <connection from="right1D1" to="D1C1" fromLane="2" toLane="2" via=":D1_6_2" tl="D1" linkIndex="8" dir="s" state="o"/>
    <connection from="right1D1" to="D1D0" fromLane="2" toLane="2" via=":D1_9_0" tl="D1" linkIndex="9" dir="l" state="o"/>
    <connection from="right2D2" to="D2D3" fromLane="0" toLane="0" via=":D2_5_0" tl="D2" linkIndex="5" dir="r" state="o"/>
    <connection from="right2D2" to="D2C2" fromLane="0" toLane="0" via=":D2_6_0" tl="D2" linkIndex="6" dir="s" state="o"/>
    <connection from="right2D2" to="D2C2" fromLane="1" toLane="1" via=":D2_6_1" tl="D2" linkIndex="7" dir="s" state="o"/>
    <connection from="right2D2" to="D2C2" fromLane="2" toLane="2" via=":D2_6_2" tl="D2" linkIndex="8" dir="s" state="o"/>
    <connection from="right2D2" to="D2D1" fromLane="2" toLane="2" via=":D2_9_0" tl="D2" linkIndex="9" dir="l" state="o"/>
    <connection from="right3D3" to="D3top3" fromLane="0" toLane="0" via=":D3_5_0" tl="D3" linkIndex="5" dir="r" state="o"/>
    <connection from="right3D3" to="D3C3" fromLane="0" toLane="0" via=":D3_6_0" tl="D3" linkIndex="6" dir="s" state="o"/>
    <connection from="right3D3" to="D3C3" fromLane="1" toLane="1" via=":D3_6_1" tl="D3" linkIndex="7" dir="s" state="o"/>
    <connection from="right3D3" to="D3C3" fromLane="2" toLane="2" via=":D3_6_2" tl="D3" linkIndex="8" dir="s" state="o"/>
    <connection from="right3D3" to="D3D2" fromLane="2" toLane="2" via=":D3_9_0" tl="D3" linkIndex="9" dir="l" state="o"/>
    <connection from="top0A3" to="A3left3" fromLane="0" toLane="0" via=":A3_0_0" tl="A3" linkIndex="0" dir="r" state="O"/>
    <connection from="top0A3" to="A3A2" fromLane="0" toLane="0" via=":A3_1_0" tl="A3" linkIndex="1" dir="s" state="O"/>
    <connection from="top0A3" to="A3A2" fromLane="1" toLane="1" via=":A3_1_1" tl="A3" linkIndex="2" dir="s" state="O"/>
    <connection from="top0A3" to="A3A2" fromLane="2" toLane="2" via=":A3_1_2" tl="A3" linkIndex="3" dir="s" state="O"/>
    <connection from="top0A3" to="A3B3" fromLane="2" toLane="2" via=":A3_4_0" tl="A3" linkIndex="4" dir="l" state="o"/>
    <connection from="top1B3" to="B3A3" fromLane="0" toLane="0" via=":B3_0_0" tl="B3" linkIndex="0" dir="r" state="O"/>
    <connection from="top1B3" to="B3B2" fromLane="0" toLane="0" via=":B3_1_0" tl="B3" linkIndex="1" dir="s" state="O"/>
    <connection from="top1B3" to="B3B2" fromLane="1" toLane="1" via=":B3_1_1" tl="B3" linkIndex="2" dir="s" state="O"/>
    <connection from="top1B3" to="B3B2" fromLane="2" toLane="2" via=":B3_1_2" tl="B3" linkIndex="3" dir="s" state="O"/>
    <connection from="top1B3" to="B3C3" fromLane="2" toLane="2" via=":B3_4_0" tl="B3" linkIndex="4" dir="l" state="o"/>
    <connection from="top2C3" to="C3B3" fromLane="0" toLane="0" via=":C3_0_0" tl="C3" linkIndex="0" dir="r" state="O"/>
    <connection from="top2C3" to="C3C2" fromLane="0" toLane="0" via=":C3_1_0" tl="C3" linkIndex="1" dir="s" state="O"/>
    <connection from="top2C3" to="C3C2" fromLane="1" toLane="1" via=":C3_1_1" tl="C3" linkIndex="2" dir="s" state="O"/>
    <connection from="top2C3" to="C3C2" fromLane="2" toLane="2" via=":C3_1_2" tl="C3" linkIndex="3" dir="s" state="O"/>
    <connection from="top2C3" to="C3D3" fromLane="2" toLane="2" via=":C3_4_0" tl="C3" linkIndex="4" dir="l" state="o"/>
    <connection from="top3D3" to="D3C3" fromLane="0" toLane="0" via=":D3_0_0" tl="D3" linkIndex="0" dir="r" state="O"/>
    <connection from="top3D3" to="D3D2" fromLane="0" toLane="0" via=":D3_1_0" tl="D3" linkIndex="1" dir="s" state="O"/>
    <connection from="top3D3" to="D3D2" fromLane="1" toLane="1" via=":D3_1_1" tl="D3" linkIndex="2" dir="s" state="O"/>
    <connection from="top3D3" to="D3D2" fromLane="2" toLane="2" via=":D3_1_2" tl="D3" linkIndex="3" dir="s" state="O"/>
    <connection from="top3D3" to="D3right3" fromLane="2" toLane="1" via=":D3_4_0" tl="D3" linkIndex="4" dir="l" state="o"/>

    <connection from=":A0_0" to="A0left0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_1" to="A0bottom0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_1" to="A0bottom0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A0_3" to="A0B0" fromLane="0" toLane="2" via=":A0_18_0" dir="l" state="m"/>
    <connection from=":A0_18" to="A0B0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A0_4" to="A0A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_5" to="A0left0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_5" to="A0left0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A0_7" to="A0bottom0" fromLane="0" toLane="1" via=":A0_19_0" dir="l" state="m"/>
    <connection from=":A0_19" to="A0bottom0" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":A0_8" to="A0B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_9" to="A0A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_9" to="A0A1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A0_9" to="A0A1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A0_12" to="A0left0" fromLane="0" toLane="1" via=":A0_20_0" dir="l" state="m"/>
    <connection from=":A0_20" to="A0left0" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":A0_13" to="A0bottom0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A0_14" to="A0B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A0_14" to="A0B0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A0_14" to="A0B0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A0_17" to="A0A1" fromLane="0" toLane="2" via=":A0_21_0" dir="l" state="m"/>
    <connection from=":A0_21" to="A0A1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A1_0" to="A1left1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_1" to="A1A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_1" to="A1A0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_1" to="A1A0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A1_4" to="A1B1" fromLane="0" toLane="2" via=":A1_19_0" dir="l" state="m"/>
    <connection from=":A1_19" to="A1B1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A1_5" to="A1A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_6" to="A1left1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_6" to="A1left1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_8" to="A1A0" fromLane="0" toLane="2" via=":A1_20_0" dir="l" state="m"/>
    <connection from=":A1_20" to="A1A0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A1_9" to="A1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_10" to="A1A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_10" to="A1A2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_10" to="A1A2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A1_13" to="A1left1" fromLane="0" toLane="1" via=":A1_21_0" dir="l" state="m"/>
    <connection from=":A1_21" to="A1left1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":A1_14" to="A1A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_15" to="A1B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_15" to="A1B1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_15" to="A1B1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A1_18" to="A1A2" fromLane="0" toLane="2" via=":A1_22_0" dir="l" state="m"/>
    <connection from=":A1_22" to="A1A2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A2_0" to="A2left2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_1" to="A2A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_1" to="A2A1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A2_1" to="A2A1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A2_4" to="A2B2" fromLane="0" toLane="2" via=":A2_19_0" dir="l" state="m"/>
    <connection from=":A2_19" to="A2B2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A2_5" to="A2A3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_6" to="A2left2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_6" to="A2left2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A2_8" to="A2A1" fromLane="0" toLane="2" via=":A2_20_0" dir="l" state="m"/>
    <connection from=":A2_20" to="A2A1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A2_9" to="A2B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_10" to="A2A3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_10" to="A2A3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A2_10" to="A2A3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A2_13" to="A2left2" fromLane="0" toLane="1" via=":A2_21_0" dir="l" state="m"/>
    <connection from=":A2_21" to="A2left2" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":A2_14" to="A2A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_15" to="A2B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_15" to="A2B2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A2_15" to="A2B2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A2_18" to="A2A3" fromLane="0" toLane="2" via=":A2_22_0" dir="l" state="m"/>
    <connection from=":A2_22" to="A2A3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A3_0" to="A3left3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A3_1" to="A3A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A3_1" to="A3A2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A3_1" to="A3A2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A3_4" to="A3B3" fromLane="0" toLane="2" via=":A3_18_0" dir="l" state="m"/>
    <connection from=":A3_18" to="A3B3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A3_5" to="A3top0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A3_6" to="A3left3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A3_6" to="A3left3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A3_8" to="A3A2" fromLane="0" toLane="2" via=":A3_19_0" dir="l" state="m"/>
    <connection from=":A3_19" to="A3A2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A3_9" to="A3B3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A3_10" to="A3top0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A3_10" to="A3top0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A3_12" to="A3left3" fromLane="0" toLane="1" via=":A3_20_0" dir="l" state="m"/>
    <connection from=":A3_20" to="A3left3" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":A3_13" to="A3A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A3_14" to="A3B3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A3_14" to="A3B3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A3_14" to="A3B3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A3_17" to="A3top0" fromLane="0" toLane="1" via=":A3_21_0" dir="l" state="m"/>
    <connection from=":A3_21" to="A3top0" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":B0_0" to="B0A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_1" to="B0bottom1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_1" to="B0bottom1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_3" to="B0C0" fromLane="0" toLane="2" via=":B0_19_0" dir="l" state="m"/>
    <connection from=":B0_19" to="B0C0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B0_4" to="B0B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B0_8" to="B0bottom1" fromLane="0" toLane="1" via=":B0_20_0" dir="l" state="m"/>
    <connection from=":B0_20" to="B0bottom1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":B0_9" to="B0C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_10" to="B0B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_10" to="B0B1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_10" to="B0B1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B0_13" to="B0A0" fromLane="0" toLane="2" via=":B0_21_0" dir="l" state="m"/>
    <connection from=":B0_21" to="B0A0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B0_14" to="B0bottom1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_15" to="B0C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_15" to="B0C0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_15" to="B0C0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B0_18" to="B0B1" fromLane="0" toLane="2" via=":B0_22_0" dir="l" state="m"/>
    <connection from=":B0_22" to="B0B1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_0" to="B1A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B1_4" to="B1C1" fromLane="0" toLane="2" via=":B1_20_0" dir="l" state="m"/>
    <connection from=":B1_20" to="B1C1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_5" to="B1B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_6" to="B1A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_6" to="B1A1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_6" to="B1A1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B1_9" to="B1B0" fromLane="0" toLane="2" via=":B1_21_0" dir="l" state="m"/>
    <connection from=":B1_21" to="B1B0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_10" to="B1C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_11" to="B1B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_11" to="B1B2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_11" to="B1B2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B1_14" to="B1A1" fromLane="0" toLane="2" via=":B1_22_0" dir="l" state="m"/>
    <connection from=":B1_22" to="B1A1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_15" to="B1B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_16" to="B1C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_16" to="B1C1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_16" to="B1C1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B1_19" to="B1B2" fromLane="0" toLane="2" via=":B1_23_0" dir="l" state="m"/>
    <connection from=":B1_23" to="B1B2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B2_0" to="B2A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_1" to="B2B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_1" to="B2B1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B2_1" to="B2B1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B2_4" to="B2C2" fromLane="0" toLane="2" via=":B2_20_0" dir="l" state="m"/>
    <connection from=":B2_20" to="B2C2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B2_5" to="B2B3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_6" to="B2A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_6" to="B2A2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B2_6" to="B2A2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B2_9" to="B2B1" fromLane="0" toLane="2" via=":B2_21_0" dir="l" state="m"/>
    <connection from=":B2_21" to="B2B1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B2_10" to="B2C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_11" to="B2B3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_11" to="B2B3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B2_11" to="B2B3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B2_14" to="B2A2" fromLane="0" toLane="2" via=":B2_22_0" dir="l" state="m"/>
    <connection from=":B2_22" to="B2A2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B2_15" to="B2B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_16" to="B2C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_16" to="B2C2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B2_16" to="B2C2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B2_19" to="B2B3" fromLane="0" toLane="2" via=":B2_23_0" dir="l" state="m"/>
    <connection from=":B2_23" to="B2B3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B3_0" to="B3A3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B3_1" to="B3B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B3_1" to="B3B2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B3_1" to="B3B2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B3_4" to="B3C3" fromLane="0" toLane="2" via=":B3_19_0" dir="l" state="m"/>
    <connection from=":B3_19" to="B3C3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B3_5" to="B3top1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B3_6" to="B3A3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B3_6" to="B3A3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B3_6" to="B3A3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B3_9" to="B3B2" fromLane="0" toLane="2" via=":B3_20_0" dir="l" state="m"/>
    <connection from=":B3_20" to="B3B2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B3_10" to="B3C3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B3_11" to="B3top1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B3_11" to="B3top1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B3_13" to="B3A3" fromLane="0" toLane="2" via=":B3_21_0" dir="l" state="m"/>
    <connection from=":B3_21" to="B3A3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B3_14" to="B3B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B3_15" to="B3C3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B3_15" to="B3C3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B3_15" to="B3C3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B3_18" to="B3top1" fromLane="0" toLane="1" via=":B3_22_0" dir="l" state="m"/>
    <connection from=":B3_22" to="B3top1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C0_0" to="C0B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_1" to="C0bottom2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_1" to="C0bottom2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C0_3" to="C0D0" fromLane="0" toLane="2" via=":C0_19_0" dir="l" state="m"/>
    <connection from=":C0_19" to="C0D0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C0_4" to="C0C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_5" to="C0B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_5" to="C0B0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C0_5" to="C0B0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C0_8" to="C0bottom2" fromLane="0" toLane="1" via=":C0_20_0" dir="l" state="m"/>
    <connection from=":C0_20" to="C0bottom2" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C0_9" to="C0D0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_10" to="C0C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_10" to="C0C1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C0_10" to="C0C1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C0_13" to="C0B0" fromLane="0" toLane="2" via=":C0_21_0" dir="l" state="m"/>
    <connection from=":C0_21" to="C0B0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C0_14" to="C0bottom2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_15" to="C0D0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_15" to="C0D0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C0_15" to="C0D0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C0_18" to="C0C1" fromLane="0" toLane="2" via=":C0_22_0" dir="l" state="m"/>
    <connection from=":C0_22" to="C0C1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C1_0" to="C1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_1" to="C1C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_1" to="C1C0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C1_1" to="C1C0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C1_4" to="C1D1" fromLane="0" toLane="2" via=":C1_20_0" dir="l" state="m"/>
    <connection from=":C1_20" to="C1D1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C1_5" to="C1C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_6" to="C1B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_6" to="C1B1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C1_6" to="C1B1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C1_9" to="C1C0" fromLane="0" toLane="2" via=":C1_21_0" dir="l" state="m"/>
    <connection from=":C1_21" to="C1C0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C1_10" to="C1D1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_11" to="C1C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_11" to="C1C2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C1_11" to="C1C2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C1_14" to="C1B1" fromLane="0" toLane="2" via=":C1_22_0" dir="l" state="m"/>
    <connection from=":C1_22" to="C1B1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C1_15" to="C1C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_16" to="C1D1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_16" to="C1D1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C1_16" to="C1D1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C1_19" to="C1C2" fromLane="0" toLane="2" via=":C1_23_0" dir="l" state="m"/>
    <connection from=":C1_23" to="C1C2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C2_0" to="C2B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_1" to="C2C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_1" to="C2C1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C2_1" to="C2C1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C2_4" to="C2D2" fromLane="0" toLane="2" via=":C2_20_0" dir="l" state="m"/>
    <connection from=":C2_20" to="C2D2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C2_5" to="C2C3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_6" to="C2B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_6" to="C2B2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C2_6" to="C2B2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C2_9" to="C2C1" fromLane="0" toLane="2" via=":C2_21_0" dir="l" state="m"/>
    <connection from=":C2_21" to="C2C1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C2_10" to="C2D2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_11" to="C2C3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_11" to="C2C3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C2_11" to="C2C3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C2_14" to="C2B2" fromLane="0" toLane="2" via=":C2_22_0" dir="l" state="m"/>
    <connection from=":C2_22" to="C2B2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C2_15" to="C2C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_16" to="C2D2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_16" to="C2D2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C2_16" to="C2D2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C2_19" to="C2C3" fromLane="0" toLane="2" via=":C2_23_0" dir="l" state="m"/>
    <connection from=":C2_23" to="C2C3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C3_0" to="C3B3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C3_1" to="C3C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C3_1" to="C3C2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C3_1" to="C3C2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C3_4" to="C3D3" fromLane="0" toLane="2" via=":C3_19_0" dir="l" state="m"/>
    <connection from=":C3_19" to="C3D3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C3_5" to="C3top2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C3_6" to="C3B3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C3_6" to="C3B3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C3_6" to="C3B3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C3_9" to="C3C2" fromLane="0" toLane="2" via=":C3_20_0" dir="l" state="m"/>
    <connection from=":C3_20" to="C3C2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C3_10" to="C3D3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C3_11" to="C3top2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C3_11" to="C3top2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C3_13" to="C3B3" fromLane="0" toLane="2" via=":C3_21_0" dir="l" state="m"/>
    <connection from=":C3_21" to="C3B3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":C3_14" to="C3C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C3_15" to="C3D3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C3_15" to="C3D3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C3_15" to="C3D3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":C3_18" to="C3top2" fromLane="0" toLane="1" via=":C3_22_0" dir="l" state="m"/>
    <connection from=":C3_22" to="C3top2" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":D0_0" to="D0C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D0_1" to="D0bottom3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D0_1" to="D0bottom3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D0_3" to="D0right0" fromLane="0" toLane="1" via=":D0_18_0" dir="l" state="m"/>
    <connection from=":D0_18" to="D0right0" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":D0_4" to="D0D1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D0_5" to="D0C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D0_5" to="D0C0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D0_5" to="D0C0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D0_8" to="D0bottom3" fromLane="0" toLane="1" via=":D0_19_0" dir="l" state="m"/>
    <connection from=":D0_19" to="D0bottom3" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":D0_9" to="D0right0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D0_10" to="D0D1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D0_10" to="D0D1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D0_10" to="D0D1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D0_13" to="D0C0" fromLane="0" toLane="2" via=":D0_20_0" dir="l" state="m"/>
    <connection from=":D0_20" to="D0C0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D0_14" to="D0bottom3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D0_15" to="D0right0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D0_15" to="D0right0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D0_17" to="D0D1" fromLane="0" toLane="2" via=":D0_21_0" dir="l" state="m"/>
    <connection from=":D0_21" to="D0D1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D1_0" to="D1C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D1_1" to="D1D0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D1_1" to="D1D0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D1_1" to="D1D0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D1_4" to="D1right1" fromLane="0" toLane="1" via=":D1_19_0" dir="l" state="m"/>
    <connection from=":D1_19" to="D1right1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":D1_5" to="D1D2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D1_6" to="D1C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D1_6" to="D1C1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D1_6" to="D1C1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D1_9" to="D1D0" fromLane="0" toLane="2" via=":D1_20_0" dir="l" state="m"/>
    <connection from=":D1_20" to="D1D0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D1_10" to="D1right1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D1_11" to="D1D2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D1_11" to="D1D2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D1_11" to="D1D2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D1_14" to="D1C1" fromLane="0" toLane="2" via=":D1_21_0" dir="l" state="m"/>
    <connection from=":D1_21" to="D1C1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D1_15" to="D1D0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D1_16" to="D1right1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D1_16" to="D1right1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D1_18" to="D1D2" fromLane="0" toLane="2" via=":D1_22_0" dir="l" state="m"/>
    <connection from=":D1_22" to="D1D2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D2_0" to="D2C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D2_1" to="D2D1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D2_1" to="D2D1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D2_1" to="D2D1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D2_4" to="D2right2" fromLane="0" toLane="1" via=":D2_19_0" dir="l" state="m"/>
    <connection from=":D2_19" to="D2right2" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":D2_5" to="D2D3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D2_6" to="D2C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D2_6" to="D2C2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D2_6" to="D2C2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D2_9" to="D2D1" fromLane="0" toLane="2" via=":D2_20_0" dir="l" state="m"/>
    <connection from=":D2_20" to="D2D1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D2_10" to="D2right2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D2_11" to="D2D3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D2_11" to="D2D3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D2_11" to="D2D3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D2_14" to="D2C2" fromLane="0" toLane="2" via=":D2_21_0" dir="l" state="m"/>
    <connection from=":D2_21" to="D2C2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D2_15" to="D2D1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D2_16" to="D2right2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D2_16" to="D2right2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D2_18" to="D2D3" fromLane="0" toLane="2" via=":D2_22_0" dir="l" state="m"/>
    <connection from=":D2_22" to="D2D3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D3_0" to="D3C3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D3_1" to="D3D2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D3_1" to="D3D2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D3_1" to="D3D2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D3_4" to="D3right3" fromLane="0" toLane="1" via=":D3_18_0" dir="l" state="m"/>
    <connection from=":D3_18" to="D3right3" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":D3_5" to="D3top3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D3_6" to="D3C3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D3_6" to="D3C3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D3_6" to="D3C3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":D3_9" to="D3D2" fromLane="0" toLane="2" via=":D3_19_0" dir="l" state="m"/>
    <connection from=":D3_19" to="D3D2" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D3_10" to="D3right3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D3_11" to="D3top3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D3_11" to="D3top3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D3_13" to="D3C3" fromLane="0" toLane="2" via=":D3_20_0" dir="l" state="m"/>
    <connection from=":D3_20" to="D3C3" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":D3_14" to="D3D2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D3_15" to="D3right3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D3_15" to="D3right3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D3_17" to="D3top3" fromLane="0" toLane="1" via=":D3_21_0" dir="l" state="m"/>
    <connection from=":D3_21" to="D3top3" fromLane="0" toLane="1" dir="l" state="M"/>

</net>
