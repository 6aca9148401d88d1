<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-21T20:41:08.244192+00:00 by Eclipse SUMO netgenerate 1.28.0
<netgenerateConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netgenerateConfiguration.xsd">

    <grid_network>
        <grid value="true"/>
        <grid.length value="200.0"/>
        <grid.x-number value="2"/>
        <grid.y-number value="2"/>
        <grid.x-attach-length value="200.0"/>
        <grid.y-attach-length value="200.0"/>
    </grid_network>

    <output>
        <output-file value="/work/main/src/tdlab/envs/traffic/data/grid2x2.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,600.00,600.00" origBoundary="0.00,0.00,600.00,600.00" projParameter="!"/>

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
        <lane id=":A1_4_0" index="0" speed="10.36" length="7.16" shape="198.40,413.60 199.35,406.95 199.58,406.57"/>
    </edge>
    <edge id=":A1_18" function="internal">
        <lane id=":A1_18_0" index="0" speed="10.36" length="17.36" shape="199.58,406.57 202.20,402.20 206.95,399.35 213.60,398.40"/>
    </edge>
    <edge id=":A1_5" function="internal">
        <lane id=":A1_5_0" index="0" speed="7.33" length="11.73" shape="213.60,408.00 209.75,408.35 207.00,409.40 205.35,411.15 204.80,413.60"/>
    </edge>
    <edge id=":A1_6" function="internal">
        <lane id=":A1_6_0" index="0" speed="13.89" length="27.43" shape="213.60,408.00 204.98,407.50 198.61,406.40 192.94,405.30 186.40,404.80"/>
        <lane id=":A1_6_1" index="1" speed="13.89" length="27.43" shape="213.60,404.80 204.98,404.30 198.61,403.20 192.94,402.10 186.40,401.60"/>
    </edge>
    <edge id=":A1_8" function="internal">
        <lane id=":A1_8_0" index="0" speed="10.36" length="5.01" shape="213.60,401.60 208.64,400.89"/>
    </edge>
    <edge id=":A1_19" function="internal">
        <lane id=":A1_19_0" index="0" speed="10.36" length="19.50" shape="208.64,400.89 206.95,400.65 202.20,397.80 199.35,393.05 198.40,386.40"/>
    </edge>
    <edge id=":A1_9" function="internal">
        <lane id=":A1_9_0" index="0" speed="6.51" length="9.03" shape="208.00,386.40 208.35,388.85 209.40,390.60 211.15,391.65 213.60,392.00"/>
    </edge>
    <edge id=":A1_10" function="internal">
        <lane id=":A1_10_0" index="0" speed="13.89" length="27.43" shape="208.00,386.40 207.50,395.02 206.40,401.39 205.30,407.06 204.80,413.60"/>
        <lane id=":A1_10_1" index="1" speed="13.89" length="27.43" shape="204.80,386.40 204.30,395.02 203.20,401.39 202.10,407.06 201.60,413.60"/>
    </edge>
    <edge id=":A1_12" function="internal">
        <lane id=":A1_12_0" index="0" speed="10.36" length="5.01" shape="201.60,386.40 200.89,391.36"/>
    </edge>
    <edge id=":A1_20" function="internal">
        <lane id=":A1_20_0" index="0" speed="10.36" length="19.50" shape="200.89,391.36 200.65,393.05 197.80,397.80 193.05,400.65 186.40,401.60"/>
    </edge>
    <edge id=":A1_13" function="internal">
        <lane id=":A1_13_0" index="0" speed="6.51" length="9.03" shape="186.40,392.00 188.85,391.65 190.60,390.60 191.65,388.85 192.00,386.40"/>
    </edge>
    <edge id=":A1_14" function="internal">
        <lane id=":A1_14_0" index="0" speed="13.89" length="27.20" shape="186.40,392.00 213.60,392.00"/>
        <lane id=":A1_14_1" index="1" speed="13.89" length="27.20" shape="186.40,395.20 213.60,395.20"/>
        <lane id=":A1_14_2" index="2" speed="13.89" length="27.20" shape="186.40,398.40 213.60,398.40"/>
    </edge>
    <edge id=":A1_17" function="internal">
        <lane id=":A1_17_0" index="0" speed="10.36" length="7.16" shape="186.40,398.40 193.05,399.35 193.43,399.58"/>
    </edge>
    <edge id=":A1_21" function="internal">
        <lane id=":A1_21_0" index="0" speed="10.36" length="17.36" shape="193.43,399.58 197.80,402.20 200.65,406.95 201.60,413.60"/>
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
    <edge id=":B0_18" function="internal">
        <lane id=":B0_18_0" index="0" speed="10.36" length="19.50" shape="399.11,208.64 399.35,206.95 402.20,202.20 406.95,199.35 413.60,198.40"/>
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
        <lane id=":B0_8_0" index="0" speed="10.36" length="7.16" shape="413.60,201.60 406.95,200.65 406.57,200.42"/>
    </edge>
    <edge id=":B0_19" function="internal">
        <lane id=":B0_19_0" index="0" speed="10.36" length="17.36" shape="406.57,200.42 402.20,197.80 399.35,193.05 398.40,186.40"/>
    </edge>
    <edge id=":B0_9" function="internal">
        <lane id=":B0_9_0" index="0" speed="7.33" length="11.73" shape="408.00,186.40 408.35,190.25 409.40,193.00 411.15,194.65 413.60,195.20"/>
    </edge>
    <edge id=":B0_10" function="internal">
        <lane id=":B0_10_0" index="0" speed="13.89" length="27.20" shape="408.00,186.40 408.00,213.60"/>
        <lane id=":B0_10_1" index="1" speed="13.89" length="27.20" shape="404.80,186.40 404.80,213.60"/>
        <lane id=":B0_10_2" index="2" speed="13.89" length="27.20" shape="401.60,186.40 401.60,213.60"/>
    </edge>
    <edge id=":B0_13" function="internal">
        <lane id=":B0_13_0" index="0" speed="10.36" length="7.16" shape="401.60,186.40 400.65,193.05 400.42,193.43"/>
    </edge>
    <edge id=":B0_20" function="internal">
        <lane id=":B0_20_0" index="0" speed="10.36" length="17.36" shape="400.42,193.43 397.80,197.80 393.05,200.65 386.40,201.60"/>
    </edge>
    <edge id=":B0_14" function="internal">
        <lane id=":B0_14_0" index="0" speed="7.33" length="11.73" shape="386.40,192.00 390.25,191.65 393.00,190.60 394.65,188.85 395.20,186.40"/>
    </edge>
    <edge id=":B0_15" function="internal">
        <lane id=":B0_15_0" index="0" speed="13.89" length="27.43" shape="386.40,192.00 395.02,192.50 401.39,193.60 407.06,194.70 413.60,195.20"/>
        <lane id=":B0_15_1" index="1" speed="13.89" length="27.43" shape="386.40,195.20 395.02,195.70 401.39,196.80 407.06,197.90 413.60,198.40"/>
    </edge>
    <edge id=":B0_17" function="internal">
        <lane id=":B0_17_0" index="0" speed="10.36" length="5.01" shape="386.40,198.40 391.36,199.11"/>
    </edge>
    <edge id=":B0_21" function="internal">
        <lane id=":B0_21_0" index="0" speed="10.36" length="19.50" shape="391.36,199.11 393.05,199.35 397.80,202.20 400.65,206.95 401.60,213.60"/>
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
        <lane id=":B1_4_0" index="0" speed="10.36" length="7.16" shape="398.40,413.60 399.35,406.95 399.58,406.57"/>
    </edge>
    <edge id=":B1_18" function="internal">
        <lane id=":B1_18_0" index="0" speed="10.36" length="17.36" shape="399.58,406.57 402.20,402.20 406.95,399.35 413.60,398.40"/>
    </edge>
    <edge id=":B1_5" function="internal">
        <lane id=":B1_5_0" index="0" speed="7.33" length="11.73" shape="413.60,408.00 409.75,408.35 407.00,409.40 405.35,411.15 404.80,413.60"/>
    </edge>
    <edge id=":B1_6" function="internal">
        <lane id=":B1_6_0" index="0" speed="13.89" length="27.20" shape="413.60,408.00 386.40,408.00"/>
        <lane id=":B1_6_1" index="1" speed="13.89" length="27.20" shape="413.60,404.80 386.40,404.80"/>
        <lane id=":B1_6_2" index="2" speed="13.89" length="27.20" shape="413.60,401.60 386.40,401.60"/>
    </edge>
    <edge id=":B1_9" function="internal">
        <lane id=":B1_9_0" index="0" speed="10.36" length="7.16" shape="413.60,401.60 406.95,400.65 406.57,400.42"/>
    </edge>
    <edge id=":B1_19" function="internal">
        <lane id=":B1_19_0" index="0" speed="10.36" length="17.36" shape="406.57,400.42 402.20,397.80 399.35,393.05 398.40,386.40"/>
    </edge>
    <edge id=":B1_10" function="internal">
        <lane id=":B1_10_0" index="0" speed="7.33" length="11.73" shape="408.00,386.40 408.35,390.25 409.40,393.00 411.15,394.65 413.60,395.20"/>
    </edge>
    <edge id=":B1_11" function="internal">
        <lane id=":B1_11_0" index="0" speed="13.89" length="27.43" shape="408.00,386.40 407.50,395.02 406.40,401.39 405.30,407.06 404.80,413.60"/>
        <lane id=":B1_11_1" index="1" speed="13.89" length="27.43" shape="404.80,386.40 404.30,395.02 403.20,401.39 402.10,407.06 401.60,413.60"/>
    </edge>
    <edge id=":B1_13" function="internal">
        <lane id=":B1_13_0" index="0" speed="10.36" length="5.01" shape="401.60,386.40 400.89,391.36"/>
    </edge>
    <edge id=":B1_20" function="internal">
        <lane id=":B1_20_0" index="0" speed="10.36" length="19.50" shape="400.89,391.36 400.65,393.05 397.80,397.80 393.05,400.65 386.40,401.60"/>
    </edge>
    <edge id=":B1_14" function="internal">
        <lane id=":B1_14_0" index="0" speed="6.51" length="9.03" shape="386.40,392.00 388.85,391.65 390.60,390.60 391.65,388.85 392.00,386.40"/>
    </edge>
    <edge id=":B1_15" function="internal">
        <lane id=":B1_15_0" index="0" speed="13.89" length="27.43" shape="386.40,392.00 395.02,392.50 401.39,393.60 407.06,394.70 413.60,395.20"/>
        <lane id=":B1_15_1" index="1" speed="13.89" length="27.43" shape="386.40,395.20 395.02,395.70 401.39,396.80 407.06,397.90 413.60,398.40"/>
    </edge>
    <edge id=":B1_17" function="internal">
        <lane id=":B1_17_0" index="0" speed="10.36" length="5.01" shape="386.40,398.40 391.36,399.11"/>
    </edge>
    <edge id=":B1_21" function="internal">
        <lane id=":B1_21_0" index="0" speed="10.36" length="19.50" shape="391.36,399.11 393.05,399.35 397.80,402.20 400.65,406.95 401.60,413.60"/>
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
    <edge id="A1B1" from="A1" to="B1" priority="-1">
        <lane id="A1B1_0" index="0" speed="13.89" length="172.80" shape="213.60,392.00 386.40,392.00"/>
        <lane id="A1B1_1" index="1" speed="13.89" length="172.80" shape="213.60,395.20 386.40,395.20"/>
        <lane id="A1B1_2" index="2" speed="13.89" length="172.80" shape="213.60,398.40 386.40,398.40"/>
    </edge>
    <edge id="A1left1" from="A1" to="left1" priority="-1">
        <lane id="A1left1_0" index="0" speed="13.89" length="186.40" shape="186.40,404.80 0.00,404.80"/>
        <lane id="A1left1_1" index="1" speed="13.89" length="186.40" shape="186.40,401.60 0.00,401.60"/>
    </edge>
    <edge id="A1top0" from="A1" to="top0" priority="-1">
        <lane id="A1top0_0" index="0" speed="13.89" length="186.40" shape="204.80,413.60 204.80,600.00"/>
        <lane id="A1top0_1" index="1" speed="13.89" length="186.40" shape="201.60,413.60 201.60,600.00"/>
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
    <edge id="B0bottom1" from="B0" to="bottom1" priority="-1">
        <lane id="B0bottom1_0" index="0" speed="13.89" length="186.40" shape="395.20,186.40 395.20,0.00"/>
        <lane id="B0bottom1_1" index="1" speed="13.89" length="186.40" shape="398.40,186.40 398.40,0.00"/>
    </edge>
    <edge id="B0right0" from="B0" to="right0" priority="-1">
        <lane id="B0right0_0" index="0" speed="13.89" length="186.40" shape="413.60,195.20 600.00,195.20"/>
        <lane id="B0right0_1" index="1" speed="13.89" length="186.40" shape="413.60,198.40 600.00,198.40"/>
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
    <edge id="B1right1" from="B1" to="right1" priority="-1">
        <lane id="B1right1_0" index="0" speed="13.89" length="186.40" shape="413.60,395.20 600.00,395.20"/>
        <lane id="B1right1_1" index="1" speed="13.89" length="186.40" shape="413.60,398.40 600.00,398.40"/>
    </edge>
    <edge id="B1top1" from="B1" to="top1" priority="-1">
        <lane id="B1top1_0" index="0" speed="13.89" length="186.40" shape="404.80,413.60 404.80,600.00"/>
        <lane id="B1top1_1" index="1" speed="13.89" length="186.40" shape="401.60,413.60 401.60,600.00"/>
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
    <edge id="right0B0" from="right0" to="B0" priority="-1">
        <lane id="right0B0_0" index="0" speed="13.89" length="186.40" shape="600.00,208.00 413.60,208.00"/>
        <lane id="right0B0_1" index="1" speed="13.89" length="186.40" shape="600.00,204.80 413.60,204.80"/>
        <lane id="right0B0_2" index="2" speed="13.89" length="186.40" shape="600.00,201.60 413.60,201.60"/>
    </edge>
    <edge id="right1B1" from="right1" to="B1" priority="-1">
        <lane id="right1B1_0" index="0" speed="13.89" length="186.40" shape="600.00,408.00 413.60,408.00"/>
        <lane id="right1B1_1" index="1" speed="13.89" length="186.40" shape="600.00,404.80 413.60,404.80"/>
        <lane id="right1B1_2" index="2" speed="13.89" length="186.40" shape="600.00,401.60 413.60,401.60"/>
    </edge>
    <edge id="top0A1" from="top0" to="A1" priority="-1">
        <lane id="top0A1_0" index="0" speed="13.89" length="186.40" shape="192.00,600.00 192.00,413.60"/>
        <lane id="top0A1_1" index="1" speed="13.89" length="186.40" shape="195.20,600.00 195.20,413.60"/>
        <lane id="top0A1_2" index="2" speed="13.89" length="186.40" shape="198.40,600.00 198.40,413.60"/>
    </edge>
    <edge id="top1B1" from="top1" to="B1" priority="-1">
        <lane id="top1B1_0" index="0" speed="13.89" length="186.40" shape="392.00,600.00 392.00,413.60"/>
        <lane id="top1B1_1" index="1" speed="13.89" length="186.40" shape="395.20,600.00 395.20,413.60"/>
        <lane id="top1B1_2" index="2" speed="13.89" length="186.40" shape="398.40,600.00 398.40,413.60"/>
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
        <phase duration="33" state="GGGgrrrrrGGGGgrrrr"/>
        <phase duration="3"  state="yyygrrrrryyyygrrrr"/>
        <phase duration="6"  state="rrrGrrrrrrrrrGrrrr"/>
        <phase duration="3"  state="rrryrrrrrrrrryrrrr"/>
        <phase duration="33" state="rrrrGGGGgrrrrrGGGg"/>
        <phase duration="3"  state="rrrryyyygrrrrryyyg"/>
        <phase duration="6"  state="rrrrrrrrGrrrrrrrrG"/>
        <phase duration="3"  state="rrrrrrrryrrrrrrrry"/>
    </tlLogic>
    <tlLogic id="B1" type="static" programID="0" offset="0">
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
    <junction id="A1" type="traffic_light" x="200.00" y="400.00" incLanes="top0A1_0 top0A1_1 top0A1_2 B1A1_0 B1A1_1 B1A1_2 A0A1_0 A0A1_1 A0A1_2 left1A1_0 left1A1_1 left1A1_2" intLanes=":A1_0_0 :A1_1_0 :A1_1_1 :A1_1_2 :A1_18_0 :A1_5_0 :A1_6_0 :A1_6_1 :A1_19_0 :A1_9_0 :A1_10_0 :A1_10_1 :A1_20_0 :A1_13_0 :A1_14_0 :A1_14_1 :A1_14_2 :A1_21_0" shape="190.40,413.60 206.40,413.60 207.20,411.38 208.20,410.60 209.60,410.04 211.40,409.71 213.60,409.60 213.60,390.40 211.38,389.96 210.60,389.40 210.04,388.62 209.71,387.62 209.60,386.40 190.40,386.40 189.96,388.62 189.40,389.40 188.62,389.96 187.62,390.29 186.40,390.40 186.40,406.40 188.62,407.20 189.40,408.20 189.96,409.60 190.29,411.40">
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
    <junction id="B0" type="traffic_light" x="400.00" y="200.00" incLanes="B1B0_0 B1B0_1 B1B0_2 right0B0_0 right0B0_1 right0B0_2 bottom1B0_0 bottom1B0_1 bottom1B0_2 A0B0_0 A0B0_1 A0B0_2" intLanes=":B0_0_0 :B0_1_0 :B0_1_1 :B0_18_0 :B0_4_0 :B0_5_0 :B0_5_1 :B0_5_2 :B0_19_0 :B0_9_0 :B0_10_0 :B0_10_1 :B0_10_2 :B0_20_0 :B0_14_0 :B0_15_0 :B0_15_1 :B0_21_0" shape="390.40,213.60 409.60,213.60 410.04,211.38 410.60,210.60 411.38,210.04 412.38,209.71 413.60,209.60 413.60,193.60 411.38,192.80 410.60,191.80 410.04,190.40 409.71,188.60 409.60,186.40 393.60,186.40 392.80,188.62 391.80,189.40 390.40,189.96 388.60,190.29 386.40,190.40 386.40,209.60 388.62,210.04 389.40,210.60 389.96,211.38 390.29,212.38">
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
    <junction id="B1" type="traffic_light" x="400.00" y="400.00" incLanes="top1B1_0 top1B1_1 top1B1_2 right1B1_0 right1B1_1 right1B1_2 B0B1_0 B0B1_1 B0B1_2 A1B1_0 A1B1_1 A1B1_2" intLanes=":B1_0_0 :B1_1_0 :B1_1_1 :B1_1_2 :B1_18_0 :B1_5_0 :B1_6_0 :B1_6_1 :B1_6_2 :B1_19_0 :B1_10_0 :B1_11_0 :B1_11_1 :B1_20_0 :B1_14_0 :B1_15_0 :B1_15_1 :B1_21_0" shape="390.40,413.60 406.40,413.60 407.20,411.38 408.20,410.60 409.60,410.04 411.40,409.71 413.60,409.60 413.60,393.60 411.38,392.80 410.60,391.80 410.04,390.40 409.71,388.60 409.60,386.40 390.40,386.40 389.96,388.62 389.40,389.40 388.62,389.96 387.62,390.29 386.40,390.40 386.40,409.60 388.62,410.04 389.40,410.60 389.96,411.38 390.29,412.38">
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
    <junction id="left0" type="dead_end" x="0.00" y="200.00" incLanes="A0left0_0 A0left0_1" intLanes="" shape="0.00,200.00 0.00,206.40 0.00,200.00" fringe="outer"/>
    <junction id="left1" type="dead_end" x="0.00" y="400.00" incLanes="A1left1_0 A1left1_1" intLanes="" shape="0.00,400.00 0.00,406.40 0.00,400.00" fringe="outer"/>
    <junction id="right0" type="dead_end" x="600.00" y="200.00" incLanes="B0right0_0 B0right0_1" intLanes="" shape="600.00,200.00 600.00,193.60 600.00,200.00" fringe="outer"/>
    <junction id="right1" type="dead_end" x="600.00" y="400.00" incLanes="B1right1_0 B1right1_1" intLanes="" shape="600.00,400.00 600.00,393.60 600.00,400.00" fringe="outer"/>
    <junction id="top0" type="dead_end" x="200.00" y="600.00" incLanes="A1top0_0 A1top0_1" intLanes="" shape="200.00,600.00 206.40,600.00 200.00,600.00" fringe="outer"/>
    <junction id="top1" type="dead_end" x="400.00" y="600.00" incLanes="B1top1_0 B1top1_1" intLanes="" shape="400.00,600.00 406.40,600.00 400.00,600.00" fringe="outer"/>

    <junction id=":A0_18_0" type="internal" x="199.11" y="208.64" incLanes=":A0_3_0 bottom0A0_0 bottom0A0_1 bottom0A0_2" intLanes=":A0_5_0 :A0_5_1 :A0_7_0 :A0_8_0 :A0_9_0 :A0_9_1 :A0_9_2 :A0_14_0 :A0_14_1 :A0_14_2 :A0_17_0"/>
    <junction id=":A0_19_0" type="internal" x="208.64" y="200.89" incLanes=":A0_7_0 left0A0_0 left0A0_1 left0A0_2" intLanes=":A0_1_0 :A0_1_1 :A0_3_0 :A0_9_0 :A0_9_1 :A0_9_2 :A0_12_0 :A0_13_0 :A0_14_0 :A0_14_1 :A0_14_2"/>
    <junction id=":A0_20_0" type="internal" x="200.42" y="193.43" incLanes=":A0_12_0 A1A0_0 A1A0_1" intLanes=":A0_0_0 :A0_1_0 :A0_1_1 :A0_5_0 :A0_5_1 :A0_7_0 :A0_14_0 :A0_14_1 :A0_14_2 :A0_17_0"/>
    <junction id=":A0_21_0" type="internal" x="193.43" y="199.58" incLanes=":A0_17_0 B0A0_0 B0A0_1" intLanes=":A0_1_0 :A0_1_1 :A0_3_0 :A0_4_0 :A0_5_0 :A0_5_1 :A0_9_0 :A0_9_1 :A0_9_2 :A0_12_0"/>
    <junction id=":A1_18_0" type="internal" x="199.58" y="406.57" incLanes=":A1_4_0 A0A1_0 A0A1_1" intLanes=":A1_6_0 :A1_6_1 :A1_8_0 :A1_9_0 :A1_10_0 :A1_10_1 :A1_14_0 :A1_14_1 :A1_14_2 :A1_17_0"/>
    <junction id=":A1_19_0" type="internal" x="208.64" y="400.89" incLanes=":A1_8_0 left1A1_0 left1A1_1 left1A1_2" intLanes=":A1_1_0 :A1_1_1 :A1_1_2 :A1_4_0 :A1_10_0 :A1_10_1 :A1_12_0 :A1_13_0 :A1_14_0 :A1_14_1 :A1_14_2"/>
    <junction id=":A1_20_0" type="internal" x="200.89" y="391.36" incLanes=":A1_12_0 top0A1_0 top0A1_1 top0A1_2" intLanes=":A1_0_0 :A1_1_0 :A1_1_1 :A1_1_2 :A1_6_0 :A1_6_1 :A1_8_0 :A1_14_0 :A1_14_1 :A1_14_2 :A1_17_0"/>
    <junction id=":A1_21_0" type="internal" x="193.43" y="399.58" incLanes=":A1_17_0 B1A1_0 B1A1_1" intLanes=":A1_1_0 :A1_1_1 :A1_1_2 :A1_4_0 :A1_5_0 :A1_6_0 :A1_6_1 :A1_10_0 :A1_10_1 :A1_12_0"/>
    <junction id=":B0_18_0" type="internal" x="399.11" y="208.64" incLanes=":B0_3_0 bottom1B0_0 bottom1B0_1 bottom1B0_2" intLanes=":B0_5_0 :B0_5_1 :B0_5_2 :B0_8_0 :B0_9_0 :B0_10_0 :B0_10_1 :B0_10_2 :B0_15_0 :B0_15_1 :B0_17_0"/>
    <junction id=":B0_19_0" type="internal" x="406.57" y="200.42" incLanes=":B0_8_0 A0B0_0 A0B0_1" intLanes=":B0_1_0 :B0_1_1 :B0_3_0 :B0_10_0 :B0_10_1 :B0_10_2 :B0_13_0 :B0_14_0 :B0_15_0 :B0_15_1"/>
    <junction id=":B0_20_0" type="internal" x="400.42" y="193.43" incLanes=":B0_13_0 B1B0_0 B1B0_1" intLanes=":B0_0_0 :B0_1_0 :B0_1_1 :B0_5_0 :B0_5_1 :B0_5_2 :B0_8_0 :B0_15_0 :B0_15_1 :B0_17_0"/>
    <junction id=":B0_21_0" type="internal" x="391.36" y="199.11" incLanes=":B0_17_0 right0B0_0 right0B0_1 right0B0_2" intLanes=":B0_1_0 :B0_1_1 :B0_3_0 :B0_4_0 :B0_5_0 :B0_5_1 :B0_5_2 :B0_10_0 :B0_10_1 :B0_10_2 :B0_13_0"/>
    <junction id=":B1_18_0" type="internal" x="399.58" y="406.57" incLanes=":B1_4_0 B0B1_0 B0B1_1" intLanes=":B1_6_0 :B1_6_1 :B1_6_2 :B1_9_0 :B1_10_0 :B1_11_0 :B1_11_1 :B1_15_0 :B1_15_1 :B1_17_0"/>
    <junction id=":B1_19_0" type="internal" x="406.57" y="400.42" incLanes=":B1_9_0 A1B1_0 A1B1_1" intLanes=":B1_1_0 :B1_1_1 :B1_1_2 :B1_4_0 :B1_11_0 :B1_11_1 :B1_13_0 :B1_14_0 :B1_15_0 :B1_15_1"/>
    <junction id=":B1_20_0" type="internal" x="400.89" y="391.36" incLanes=":B1_13_0 top1B1_0 top1B1_1 top1B1_2" intLanes=":B1_0_0 :B1_1_0 :B1_1_1 :B1_1_2 :B1_6_0 :B1_6_1 :B1_6_2 :B1_9_0 :B1_15_0 :B1_15_1 :B1_17_0"/>
    <junction id=":B1_21_0" type="internal" x="391.36" y="399.11" incLanes=":B1_17_0 right1B1_0 right1B1_1 right1B1_2" intLanes=":B1_1_0 :B1_1_1 :B1_1_2 :B1_4_0 :B1_5_0 :B1_6_0 :B1_6_1 :B1_6_2 :B1_11_0 :B1_11_1 :B1_13_0"/>

    <connection from="A0A1" to="A1B1" fromLane="0" toLane="0" via=":A1_9_0" tl="A1" linkIndex="9" dir="r" state="O"/>
    <connection from="A0A1" to="A1top0" fromLane="0" toLane="0" via=":A1_10_0" tl="A1" linkIndex="10" dir="s" state="O"/>
    <connection from="A0A1" to="A1top0" fromLane="1" toLane="1" via=":A1_10_1" tl="A1" linkIndex="11" dir="s" state="O"/>
    <connection from="A0A1" to="A1left1" fromLane="2" toLane="1" via=":A1_12_0" tl="A1" linkIndex="12" dir="l" state="o"/>
    <connection from="A0B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_14_0" tl="B0" linkIndex="14" dir="r" state="o"/>
    <connection from="A0B0" to="B0right0" fromLane="0" toLane="0" via=":B0_15_0" tl="B0" linkIndex="15" dir="s" state="o"/>
    <connection from="A0B0" to="B0right0" fromLane="1" toLane="1" via=":B0_15_1" tl="B0" linkIndex="16" dir="s" state="o"/>
    <connection from="A0B0" to="B0B1" fromLane="2" toLane="2" via=":B0_17_0" tl="B0" linkIndex="17" dir="l" state="o"/>
    <connection from="A1A0" to="A0left0" fromLane="0" toLane="0" via=":A0_0_0" tl="A0" linkIndex="0" dir="r" state="O"/>
    <connection from="A1A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_1_0" tl="A0" linkIndex="1" dir="s" state="O"/>
    <connection from="A1A0" to="A0bottom0" fromLane="1" toLane="1" via=":A0_1_1" tl="A0" linkIndex="2" dir="s" state="O"/>
    <connection from="A1A0" to="A0B0" fromLane="2" toLane="2" via=":A0_3_0" tl="A0" linkIndex="3" dir="l" state="o"/>
    <connection from="A1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_14_0" tl="B1" linkIndex="14" dir="r" state="o"/>
    <connection from="A1B1" to="B1right1" fromLane="0" toLane="0" via=":B1_15_0" tl="B1" linkIndex="15" dir="s" state="o"/>
    <connection from="A1B1" to="B1right1" fromLane="1" toLane="1" via=":B1_15_1" tl="B1" linkIndex="16" dir="s" state="o"/>
    <connection from="A1B1" to="B1top1" fromLane="2" toLane="1" via=":B1_17_0" tl="B1" linkIndex="17" dir="l" state="o"/>
    <connection from="B0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_4_0" tl="A0" linkIndex="4" dir="r" state="o"/>
    <connection from="B0A0" to="A0left0" fromLane="0" toLane="0" via=":A0_5_0" tl="A0" linkIndex="5" dir="s" state="o"/>
    <connection from="B0A0" to="A0left0" fromLane="1" toLane="1" via=":A0_5_1" tl="A0" linkIndex="6" dir="s" state="o"/>
    <connection from="B0A0" to="A0bottom0" fromLane="2" toLane="1" via=":A0_7_0" tl="A0" linkIndex="7" dir="l" state="o"/>
    <connection from="B0B1" to="B1right1" fromLane="0" toLane="0" via=":B1_10_0" tl="B1" linkIndex="10" dir="r" state="O"/>
    <connection from="B0B1" to="B1top1" fromLane="0" toLane="0" via=":B1_11_0" tl="B1" linkIndex="11" dir="s" state="O"/>
    <connection from="B0B1" to="B1top1" fromLane="1" toLane="1" via=":B1_11_1" tl="B1" linkIndex="12" dir="s" state="O"/>
    <connection from="B0B1" to="B1A1" fromLane="2" toLane="2" via=":B1_13_0" tl="B1" linkIndex="13" dir="l" state="o"/>
    <connection from="B1A1" to="A1top0" fromLane="0" toLane="0" via=":A1_5_0" tl="A1" linkIndex="5" dir="r" state="o"/>
    <connection from="B1A1" to="A1left1" fromLane="0" toLane="0" via=":A1_6_0" tl="A1" linkIndex="6" dir="s" state="o"/>
    <connection from="B1A1" to="A1left1" fromLane="1" toLane="1" via=":A1_6_1" tl="A1" linkIndex="7" dir="s" state="o"/>
    <connection from="B1A1" to="A1A0" fromLane="2" toLane="2" via=":A1_8_0" tl="A1" linkIndex="8" dir="l" state="o"/>
    <connection from="B1B0" to="B0A0" fromLane="0" toLane="0" via=":B0_0_0" tl="B0" linkIndex="0" dir="r" state="O"/>
    <connection from="B1B0" to="B0bottom1" fromLane="0" toLane="0" via=":B0_1_0" tl="B0" linkIndex="1" dir="s" state="O"/>
    <connection from="B1B0" to="B0bottom1" fromLane="1" toLane="1" via=":B0_1_1" tl="B0" linkIndex="2" dir="s" state="O"/>
    <connection from="B1B0" to="B0right0" fromLane="2" toLane="1" via=":B0_3_0" tl="B0" linkIndex="3" dir="l" state="o"/>
    <connection from="bottom0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_8_0" tl="A0" linkIndex="8" dir="r" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_9_0" tl="A0" linkIndex="9" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="1" toLane="1" via=":A0_9_1" tl="A0" linkIndex="10" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0A1" fromLane="2" toLane="2" via=":A0_9_2" tl="A0" linkIndex="11" dir="s" state="O"/>
    <connection from="bottom0A0" to="A0left0" fromLane="2" toLane="1" via=":A0_12_0" tl="A0" linkIndex="12" dir="l" state="o"/>
    <connection from="bottom1B0" to="B0right0" fromLane="0" toLane="0" via=":B0_9_0" tl="B0" linkIndex="9" dir="r" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="0" toLane="0" via=":B0_10_0" tl="B0" linkIndex="10" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="1" toLane="1" via=":B0_10_1" tl="B0" linkIndex="11" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0B1" fromLane="2" toLane="2" via=":B0_10_2" tl="B0" linkIndex="12" dir="s" state="O"/>
    <connection from="bottom1B0" to="B0A0" fromLane="2" toLane="2" via=":B0_13_0" tl="B0" linkIndex="13" dir="l" state="o"/>
    <connection from="left0A0" to="A0bottom0" fromLane="0" toLane="0" via=":A0_13_0" tl="A0" linkIndex="13" dir="r" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="0" toLane="0" via=":A0_14_0" tl="A0" linkIndex="14" dir="s" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="1" toLane="1" via=":A0_14_1" tl="A0" linkIndex="15" dir="s" state="o"/>
    <connection from="left0A0" to="A0B0" fromLane="2" toLane="2" via=":A0_14_2" tl="A0" linkIndex="16" dir="s" state="o"/>
    <connection from="left0A0" to="A0A1" fromLane="2" toLane="2" via=":A0_17_0" tl="A0" linkIndex="17" dir="l" state="o"/>
    <connection from="left1A1" to="A1A0" fromLane="0" toLane="0" via=":A1_13_0" tl="A1" linkIndex="13" dir="r" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="0" toLane="0" via=":A1_14_0" tl="A1" linkIndex="14" dir="s" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="1" toLane="1" via=":A1_14_1" tl="A1" linkIndex="15" dir="s" state="o"/>
    <connection from="left1A1" to="A1B1" fromLane="2" toLane="2" via=":A1_14_2" tl="A1" linkIndex="16" dir="s" state="o"/>
    <connection from="left1A1" to="A1top0" fromLane="2" toLane="1" via=":A1_17_0" tl="A1" linkIndex="17" dir="l" state="o"/>
    <connection from="right0B0" to="B0B1" fromLane="0" toLane="0" via=":B0_4_0" tl="B0" linkIndex="4" dir="r" state="o"/>
    <connection from="right0B0" to="B0A0" fromLane="0" toLane="0" via=":B0_5_0" tl="B0" linkIndex="5" dir="s" state="o"/>
    <connection from="right0B0" to="B0A0" fromLane="1" toLane="1" via=":B0_5_1" tl="B0" linkIndex="6" dir="s" state="o"/>
    <connection from="right0B0" to="B0A0" fromLane="2" toLane="2" via=":B0_5_2" tl="B0" linkIndex="7" dir="s" state="o"/>
    <connection from="right0B0" to="B0bottom1" fromLane="2" toLane="1" via=":B0_8_0" tl="B0" linkIndex="8" dir="l" state="o"/>
    <connection from="right1B1" to="B1top1" fromLane="0" toLane="0" via=":B1_5_0" tl="B1" linkIndex="5" dir="r" state="o"/>
    <connection from="right1B1" to="B1A1" fromLane="0" toLane="0" via=":B1_6_0" tl="B1" linkIndex="6" dir="s" state="o"/>
    <connection from="right1B1" to="B1A1" fromLane="1" toLane="1" via=":B1_6_1" tl="B1" linkIndex="7" dir="s" state="o"/>
    <connection from="right1B1" to="B1A1" fromLane="2" toLane="2" via=":B1_6_2" tl="B1" linkIndex="8" dir="s" state="o"/>
    <connection from="right1B1" to="B1B0" fromLane="2" toLane="2" via=":B1_9_0" tl="B1" linkIndex="9" dir="l" state="o"/>
    <connection from="top0A1" to="A1left1" fromLane="0" toLane="0" via=":A1_0_0" tl="A1" linkIndex="0" dir="r" state="O"/>
    <connection from="top0A1" to="A1A0" fromLane="0" toLane="0" via=":A1_1_0" tl="A1" linkIndex="1" dir="s" state="O"/>
    <connection from="top0A1" to="A1A0" fromLane="1" toLane="1" via=":A1_1_1" tl="A1" linkIndex="2" dir="s" state="O"/>
    <connection from="top0A1" to="A1A0" fromLane="2" toLane="2" via=":A1_1_2" tl="A1" linkIndex="3" dir="s" state="O"/>
    <connection from="top0A1" to="A1B1" fromLane="2" toLane="2" via=":A1_4_0" tl="A1" linkIndex="4" dir="l" state="o"/>
    <connection from="top1B1" to="B1A1" fromLane="0" toLane="0" via=":B1_0_0" tl="B1" linkIndex="0" dir="r" state="O"/>
    <connection from="top1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_1_0" tl="B1" linkIndex="1" dir="s" state="O"/>
    <connection from="top1B1" to="B1B0" fromLane="1" toLane="1" via=":B1_1_1" tl="B1" linkIndex="2" dir="s" state="O"/>
    <connection from="top1B1" to="B1B0" fromLane="2" toLane="2" via=":B1_1_2" tl="B1" linkIndex="3" dir="s" state="O"/>
    <connection from="top1B1" to="B1right1" fromLane="2" toLane="1" via=":B1_4_0" tl="B1" linkIndex="4" dir="l" state="o"/>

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
    <connection from=":A1_4" to="A1B1" fromLane="0" toLane="2" via=":A1_18_0" dir="l" state="m"/>
    <connection from=":A1_18" to="A1B1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A1_5" to="A1top0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_6" to="A1left1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_6" to="A1left1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_8" to="A1A0" fromLane="0" toLane="2" via=":A1_19_0" dir="l" state="m"/>
    <connection from=":A1_19" to="A1A0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":A1_9" to="A1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_10" to="A1top0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_10" to="A1top0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_12" to="A1left1" fromLane="0" toLane="1" via=":A1_20_0" dir="l" state="m"/>
    <connection from=":A1_20" to="A1left1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":A1_13" to="A1A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_14" to="A1B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_14" to="A1B1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":A1_14" to="A1B1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":A1_17" to="A1top0" fromLane="0" toLane="1" via=":A1_21_0" dir="l" state="m"/>
    <connection from=":A1_21" to="A1top0" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":B0_0" to="B0A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_1" to="B0bottom1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_1" to="B0bottom1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_3" to="B0right0" fromLane="0" toLane="1" via=":B0_18_0" dir="l" state="m"/>
    <connection from=":B0_18" to="B0right0" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":B0_4" to="B0B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_5" to="B0A0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B0_8" to="B0bottom1" fromLane="0" toLane="1" via=":B0_19_0" dir="l" state="m"/>
    <connection from=":B0_19" to="B0bottom1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":B0_9" to="B0right0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_10" to="B0B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_10" to="B0B1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_10" to="B0B1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B0_13" to="B0A0" fromLane="0" toLane="2" via=":B0_20_0" dir="l" state="m"/>
    <connection from=":B0_20" to="B0A0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B0_14" to="B0bottom1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_15" to="B0right0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_15" to="B0right0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B0_17" to="B0B1" fromLane="0" toLane="2" via=":B0_21_0" dir="l" state="m"/>
    <connection from=":B0_21" to="B0B1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_0" to="B1A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B1_4" to="B1right1" fromLane="0" toLane="1" via=":B1_18_0" dir="l" state="m"/>
    <connection from=":B1_18" to="B1right1" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":B1_5" to="B1top1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_6" to="B1A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_6" to="B1A1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_6" to="B1A1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":B1_9" to="B1B0" fromLane="0" toLane="2" via=":B1_19_0" dir="l" state="m"/>
    <connection from=":B1_19" to="B1B0" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_10" to="B1right1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_11" to="B1top1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_11" to="B1top1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_13" to="B1A1" fromLane="0" toLane="2" via=":B1_20_0" dir="l" state="m"/>
    <connection from=":B1_20" to="B1A1" fromLane="0" toLane="2" dir="l" state="M"/>
    <connection from=":B1_14" to="B1B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_15" to="B1right1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_15" to="B1right1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":B1_17" to="B1top1" fromLane="0" toLane="1" via=":B1_21_0" dir="l" state="m"/>
    <connection from=":B1_21" to="B1top1" fromLane="0" toLane="1" dir="l" state="M"/>

</net>
