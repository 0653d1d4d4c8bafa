<?xml version="1.0" encoding="UTF-8"?>
<!-- BAG Metadata - Created with: -vSABER_5.1.3.6.4 Based on ISO19139 schema v1.0 -->
<smXML:MD_Metadata 
    xmlns:smXML="http://metadata.dgiwg.org/smXML" 
    xmlns:scXML="http://metadata.dgiwg.org/smXML" 
    xmlns:xlink="http://www.w3.org/1999/xlink" 
    xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" 
    xmlns:gml="http://www.opengis.net/gml">
  <identificationInfo>
               <smXML:BAG_DataIdentification>
                        <citation>
                            <smXML:CI_Citation>
                                   <title>JD211_public_Release_1-4_UTM.bag</title>
                                     <date>                            <smXML:CI_Date>
                                <date>2013-08-15</date>
                                <dateType>publication</dateType>
                            </smXML:CI_Date>
                                  </date>
                                       <citedResponsibleParty>
                                               <smXML:CI_ResponsibleParty>
                                                   <individualName>Name of individual responsible for the BAG</individualName>
                                                   <positionName>Position (title) of responsible individual</positionName>
                                                       <role>principalInvestigator</role>
                                            </smXML:CI_ResponsibleParty>
                                  </citedResponsibleParty>
                              </smXML:CI_Citation>
                  </citation>
               <abstract>Sample Metadata</abstract>
               <purpose>Not for navigation</purpose>
               <status>onGoing</status>
               <spatialRepresentationType>grid</spatialRepresentationType>
               <language>en</language>
               <topicCategory>elevation</topicCategory>
               <extent>
                    <smXML:EX_Extent>
                        <geographicElement>
                            <smXML:EX_GeographicBoundingBox>
                                <westBoundLongitude>-168.43</westBoundLongitude>
                                <eastBoundLongitude>-168.34</eastBoundLongitude>
                                <southBoundLatitude>65.29</southBoundLatitude>
                                <northBoundLatitude>65.32</northBoundLatitude>
                            </smXML:EX_GeographicBoundingBox>
                          </geographicElement>
                    </smXML:EX_Extent>
              </extent>
             <verticalUncertaintyType>Product Uncert</verticalUncertaintyType>
            </smXML:BAG_DataIdentification> 
     </identificationInfo>
          <metadataConstraints>
         <smXML:MD_LegalConstraints>
            <useConstraints>otherRestrictions</useConstraints>
            <otherConstraints>Not for Navigation</otherConstraints>
              </smXML:MD_LegalConstraints>
  </metadataConstraints>
        <metadataConstraints>
         <smXML:MD_SecurityConstraints>
                        <classification>Public Release</classification>
                 <userNote>Distribution Unlimited</userNote>
               </smXML:MD_SecurityConstraints>
       </metadataConstraints>
        <dataQualityInfo>
             <smXML:DQ_DataQuality>
                        <scope>
                               <smXML:DQ_Scope>
                                      <level>dataset</level>
                                </smXML:DQ_Scope>
                     </scope>
                      <lineage>
                             <smXML:LI_Lineage>
                                    <source>
                                              <smXML:LI_Source>
                                                     <description>Software: SAIC -vSABER_5.1.3.6.4; PFM=/data1/datasets/Henry/training/public_release/610612/saber_utm/layers/JD211_public_Release.pfm</description>
                                                     <sourceCitation>
                                                              <smXML:CI_Citation>
                                                                   <title>Name of dataset input</title>
                                                                  <date>                                                                                <smXML:CI_Date>
                                                                                       <date>2013-08-15</date>
                                                                                       <dateType>publication</dateType>
                                                                              </smXML:CI_Date>
                                                                      </date>
                                                                       <citedResponsibleParty>
                                                                               <smXML:CI_ResponsibleParty>
                                                                                   <individualName>Person responsible for input data</individualName>
                                                                                    <role>owner</role>
                                                                            </smXML:CI_ResponsibleParty>
                                                                  </citedResponsibleParty>
                                                              </smXML:CI_Citation>
                                                  </sourceCitation>
                                             </smXML:LI_Source>
                                    </source>
                                     <processStep>
                                         <smXML:BAG_ProcessStep>
                                                       <description>PFM Elevation Surface = CUBE Depth        ; PFM Uncertainty Surface = Final Uncertainty </description>
                                                 <dateTime>2013-08-15T19:19:32Z</dateTime>
                                                     <processor>
                                                           <smXML:CI_ResponsibleParty>
                                                                   <individualName>Joe Hydro</individualName>
                                                                    <role>user</role>
                                                             </smXML:CI_ResponsibleParty>
                                                  </processor>
                                                       <trackingId>0001</trackingId>
                                            </smXML:BAG_ProcessStep>
                                      </processStep>
                                </smXML:LI_Lineage>
                   </lineage>
            </smXML:DQ_DataQuality>
       </dataQualityInfo>
    <spatialRepresentationInfo>
           <smXML:MD_Georectified>
        <!--<smXML:MD_GridSpatialRepresentation>-->
                  <numberOfDimensions>2</numberOfDimensions>
                    <axisDimensionProperties>
                             <smXML:MD_Dimension>
                                  <dimensionName>row</dimensionName>
                                    <dimensionSize>1478</dimensionSize>
                                    <resolution>
                                          <smXML:Measure>
                                                       <smXML:value>2.0000000000000000</smXML:value>
                                                  <smXML:uom_r/>
                                                </smXML:Measure>
                                      </resolution>
                         </smXML:MD_Dimension>
                 </axisDimensionProperties>
                    <axisDimensionProperties>
                             <smXML:MD_Dimension>
                                  <dimensionName>column</dimensionName>
                                 <dimensionSize>1707</dimensionSize>
                                   <resolution>
                                          <smXML:Measure>
                                                       <smXML:value>2.0000000000000000</smXML:value>
                                                        <smXML:uom_r/>
                                                </smXML:Measure>
                                      </resolution>
                         </smXML:MD_Dimension>
                 </axisDimensionProperties>
                    <cellGeometry>point</cellGeometry>
                    <transformationParameterAvailability>false</transformationParameterAvailability>
                <checkPointAvailability>0</checkPointAvailability>
                <cornerPoints>
                    <gml:Point>
                      <gml:coordinates decimal="." cs="," ts=" ">620153.8728853729553521,7243549.9117276882752776 623567.8728853729553521,7246505.9117276882752776</gml:coordinates>
                    </gml:Point>
                </cornerPoints>
                <transformationDimensionDescription>Description</transformationDimensionDescription>
                <transformationDimensionMapping>DimMapping</transformationDimensionMapping>
                </smXML:MD_Georectified>
        <!--</smXML:MD_GridSpatialRepresentation>-->
        </spatialRepresentationInfo>
  <referenceSystemInfo>
         <smXML:MD_CRS>
                        <projection>
                          <smXML:RS_Identifier>
                                 <code>UTM</code>
                              </smXML:RS_Identifier>
                        </projection>
                 <ellipsoid>
                           <smXML:RS_Identifier>
                                 <code>WGS84</code>
                            </smXML:RS_Identifier>
                        </ellipsoid>
                  <datum>
                               <smXML:RS_Identifier>
                                 <code>WGS84</code>
                            </smXML:RS_Identifier>

                      </datum>
                <verticalDatum>
                           <smXML:RS_Identifier>
                                 <code>Mean Sea Level</code>
                            </smXML:RS_Identifier>
                        </verticalDatum>
                  <projectionParameters>
                    <smXML:MD_ProjectionParameters>
                        <zone>2</zone>
                        <standardParallel>0.0</standardParallel>
                        <longitudeOfCentralMeridian>-171.0</longitudeOfCentralMeridian>
                        <latitudeOfProjectionOrigin>0.00000000</latitudeOfProjectionOrigin>
                        <falseEasting>500000.0</falseEasting>
                        <falseNorthing>0.0</falseNorthing>
                        <scaleFactorAtEquator>0.9996</scaleFactorAtEquator>
                        <heightOfProspectivePointAboveSurface>0.0</heightOfProspectivePointAboveSurface>
                        <longitudeOfProjectionCenter>0.0</longitudeOfProjectionCenter>
                        <latitudeOfProjectionCenter>0.0</latitudeOfProjectionCenter>
                        <scaleFactorAtCenterLine>0.0</scaleFactorAtCenterLine>
                        <straightVerticalLongitudeFromPole>0.00000000</straightVerticalLongitudeFromPole>
                        <scaleFactorAtProjectionOrigin>0.0</scaleFactorAtProjectionOrigin>
                    </smXML:MD_ProjectionParameters>
                </projectionParameters>
                     <ellipsoidParameters>
                         <smXML:MD_EllipsoidParameters>
                                        <semiMajorAxis>100000.1</semiMajorAxis>
                                       <axisUnits/>
                          </smXML:MD_EllipsoidParameters>
                       </ellipsoidParameters>
                </smXML:MD_CRS>
       </referenceSystemInfo>
        <language>en</language>
  <contact>
    <smXML:CI_ResponsibleParty>
      <individualName>Joe Hydro</individualName>
      <organisationName>SAIC</organisationName>
      <role>pointOfContact</role>
    </smXML:CI_ResponsibleParty>
  </contact>
    <dateStamp>2013-08-15</dateStamp>
    <metadataStandardName>ISO 19115</metadataStandardName>
  <metadataStandardVersion>1.4.0</metadataStandardVersion>
</smXML:MD_Metadata>
